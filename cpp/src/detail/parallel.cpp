// The thread pool behind parallel_for (parallel.hpp). Threads are made when a task finds
// none idle and then kept, waiting for the next. The pool belongs to the process that
// made it: after a fork the child, which has none of its threads, makes its own.
#include "bixels/parallel.hpp"

#include <unistd.h>

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace bixels {

namespace {

// Inside a pool worker or a parallel_for's caller. Static TLS (initial-exec): a library
// dlopen'ed by OpenImageIO would otherwise give each pool thread dynamic TLS, which
// LeakSanitizer misreads at exit.
#if defined(__GNUC__)
__attribute__((tls_model("initial-exec")))
#endif
thread_local bool in_parallel = false;

// One parallel_for's tasks and what they left.
struct Batch {
    const std::function<void(std::size_t)>* task = nullptr;
    std::mutex mutex;
    std::condition_variable finished;
    std::size_t remaining = 0;
    std::exception_ptr error;

    void run(std::size_t w) {
        std::exception_ptr e;
        try {
            (*task)(w);
        } catch (...) {
            e = std::current_exception();
        }
        std::lock_guard<std::mutex> lock(mutex);
        if (e && !error) error = e;
        if (--remaining == 0) finished.notify_all();
    }
};

class Pool {
public:
    void submit(Batch* batch, std::size_t w) {
        std::lock_guard<std::mutex> lock(mutex_);
        queue_.push_back({batch, w});
        if (queue_.size() > idle_) {  // every queued task has a thread of its own
            try {
                std::thread([this] { serve(); }).detach();
            } catch (...) {  // no thread to be had: the task is not handed out
                queue_.pop_back();
                throw;
            }
            ++idle_;  // counted as waiting from now, so that the next task does not count on it
        } else {
            wake_.notify_one();
        }
    }

private:
    struct Job {
        Batch* batch;
        std::size_t index;
    };

    void serve() {
        in_parallel = true;
        std::unique_lock<std::mutex> lock(mutex_);
        for (;;) {
            wake_.wait(lock, [this] { return !queue_.empty(); });
            const Job job = queue_.front();
            queue_.pop_front();
            --idle_;
            lock.unlock();
            job.batch->run(job.index);
            lock.lock();
            ++idle_;
        }
    }

    std::mutex mutex_;
    std::condition_variable wake_;
    std::deque<Job> queue_;
    std::size_t idle_ = 0;  // threads waiting for a task, or made for one not yet taken
};

Pool& pool() {
    static std::mutex guard;
    static Pool* current = nullptr;
    static pid_t owner = 0;
    std::lock_guard<std::mutex> lock(guard);
    if (!current || owner != ::getpid()) {  // kept for the process's life: its threads never end
        current = new Pool;
        owner = ::getpid();
    }
    return *current;
}

}  // namespace

int resolve_threads(int threads) {
    if (in_parallel) return 1;
    if (threads > 0) return threads;
    const unsigned hw = std::thread::hardware_concurrency();
    return hw ? int(hw) : 1;
}

namespace detail {

void run_on_pool(std::size_t workers, const std::function<void(std::size_t)>& task) {
    Batch batch;
    batch.task = &task;
    batch.remaining = workers;
    Pool& p = pool();
    std::size_t handed = 1;  // tasks the pool took; the rest run here
    try {
        for (; handed < workers; ++handed) p.submit(&batch, handed);
    } catch (...) {  // no more threads (a resource limit): fewer run at once
    }
    const bool outer = !in_parallel;
    in_parallel = true;
    batch.run(0);
    for (std::size_t w = handed; w < workers; ++w) batch.run(w);
    in_parallel = !outer;
    std::unique_lock<std::mutex> lock(batch.mutex);
    batch.finished.wait(lock, [&] { return batch.remaining == 0; });
    if (batch.error) std::rethrow_exception(batch.error);
}

}  // namespace detail

}  // namespace bixels
