// Solving D(S) = P as a sparse system A x = b of the band of samples near boundaries
// (band_system.hpp under the model Paper, area_system.hpp under Area), A not symmetric.
// GMRES (the default) takes one product per iteration; conjugate gradients on the normal
// equations A^T A x = A^T b (CGLS) two; the paper's iteration x <- x + step (b - A x) one.
// All start from the system's start (S = P; under Area F S = P) and stop on the same
// residual, max |b - A x| over the range of P.
#include "bixels/make.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "detail/finite_pixels.hpp"
#include "make/area_system.hpp"
#include "make/band_system.hpp"
#include "bixels/display_operator.hpp"
#include "bixels/error.hpp"
#include "bixels/parallel.hpp"

namespace bixels {

namespace {

double max_abs(const std::vector<double>& v) {
    double m = 0.0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
}

// The vectors' operations below run over blocks of this many unknowns, on the threads;
// the blocks do not depend on the thread count, so neither do the sums.
constexpr std::size_t kBlock = 8192;

// Per channel dot products of unknown-major vectors, summed block by block in order;
// partial: scratch for the blocks' sums, kept by the caller (no allocation per product).
void channel_dots(const std::vector<double>& a, const std::vector<double>& b, std::size_t C, double* out,
                  int threads, std::vector<double>& partial) {
    const std::size_t blocks = (a.size() / C + kBlock - 1) / kBlock;
    partial.assign(blocks * C, 0.0);
    parallel_for(0, blocks, threads, 4, [&](std::size_t b0, std::size_t b1) {
        for (std::size_t k = b0; k < b1; ++k) {
            double* sum = &partial[k * C];
            const std::size_t end = std::min(a.size(), (k + 1) * kBlock * C);
            for (std::size_t i = k * kBlock * C; i < end; i += C)
                for (std::size_t c = 0; c < C; ++c) sum[c] += a[i + c] * b[i + c];
        }
    });
    std::fill(out, out + C, 0.0);
    for (std::size_t k = 0; k < blocks; ++k)
        for (std::size_t c = 0; c < C; ++c) out[c] += partial[k * C + c];
}

// y = sum over j of x_j * scale_j[c], plus y * keep, channel by channel (keep 0
// overwrites y); scale_j is scale + j * C.
void channel_combine(const double* scale, const std::vector<double>* x, std::size_t count, double keep,
                     std::vector<double>& y, std::size_t C, int threads) {
    parallel_for(0, y.size() / C, threads, kBlock, [&](std::size_t u0, std::size_t u1) {
        for (std::size_t i = u0 * C; i < u1 * C; i += C)
            for (std::size_t c = 0; c < C; ++c) {
                double sum = keep * y[i + c];
                for (std::size_t j = 0; j < count; ++j) sum += scale[j * C + c] * x[j][i + c];
                y[i + c] = sum;
            }
    });
}

// y = x * scale[c] + y * keep.
void channel_axpy(const double* scale, const std::vector<double>& x, double keep, std::vector<double>& y,
                  std::size_t C, int threads) {
    channel_combine(scale, &x, 1, keep, y, C, threads);
}

constexpr int kGmresRestart = 30;
constexpr int kStall = 60;  // iterations without progress before a solve gives up
constexpr double kMaxRounding = 1e-4;
// Samples this many times the pixels' magnitude (or range) are far beyond them (F^-1 alone
// amplifies by at most 4); the wildest is kept and the rest solved again, kWildRounds
// times at most (one or two do: each such direction of D has a sample or two in it).
constexpr double kFarOff = 100.0;
constexpr int kWildRounds = 8;

class Solver {
public:
    // method: opt.method, or another (a fallback) without copying opt and its callback.
    Solver(const LinearSystem& sys, const MakeOptions& opt, MakeMethod method, double range, MakeReport& report)
        : sys_(sys), opt_(opt), method_(method), range_(range), report_(report),
          max_iter_(opt.max_iterations > 0 ? opt.max_iterations : default_max_iterations(method)) {}

    std::vector<double> solve() {
        std::vector<double> x = sys_.start();
        std::vector<double> r = residual(x);
        if (record(0, r)) return x;
        switch (method_) {
            case MakeMethod::Paper: return paper(x, r);
            case MakeMethod::ConjugateGradient: return cgls(x, r);
            default: return gmres(x, r);
        }
    }

private:
    std::vector<double> residual(const std::vector<double>& x) {
        std::vector<double> ax;
        sys_.multiply(x, ax, opt_.threads);
        ++report_.operator_applications;
        std::vector<double> r = sys_.rhs();
        for (std::size_t i = 0; i < r.size(); ++i) r[i] -= ax[i];
        return r;
    }
    // Records the residual after `iteration`; true when it is small enough, or when a
    // Krylov solve left to its default iteration limit has stalled: kStall iterations
    // without halving the residual (pixels D cannot show, see MakeReport::converged).
    bool record(int iteration, const std::vector<double>& r) {
        const double res = max_abs(r) / range_;
        report_.residuals.push_back(res);
        if (iteration > 0 && opt_.progress) opt_.progress(iteration, res);
        if (!(res >= best_ * 0.5)) best_ = res, best_at_ = iteration;
        const bool may_stall = method_ != MakeMethod::Paper && opt_.max_iterations == 0;
        return res <= opt_.tolerance || (may_stall && iteration - best_at_ >= kStall);
    }

    // A fixed step diverges where it is too long for D: the best iterate is returned.
    std::vector<double> paper(std::vector<double>& x, std::vector<double>& r) {
        std::vector<double> best = x;
        double best_residual = report_.residuals.back();
        for (int it = 1; it <= max_iter_; ++it) {
            for (std::size_t i = 0; i < x.size(); ++i) x[i] += opt_.step * r[i];
            r = residual(x);
            const bool done = record(it, r);
            if (report_.residuals.back() < best_residual) best_residual = report_.residuals.back(), best = x;
            if (done) break;
        }
        return best;
    }

    // GMRES(m), one Krylov process per channel sharing the products with A. Each step
    // minimises the 2-norm residual over the Krylov space, so per product it does at least
    // as well as any fixed-step iteration. The residual vector after each step is
    // V (Q^T g_last e_last), which gives the max-norm without another product.
    std::vector<double> gmres(std::vector<double>& x, std::vector<double>& r) {
        constexpr int m = kGmresRestart;
        const std::size_t C = std::size_t(sys_.channels()), N = x.size();
        std::vector<double> w(N);
        std::vector<std::vector<double>> v(m + 1, std::vector<double>(N));
        std::vector<double> h(std::size_t(m + 1) * m * C), cs(std::size_t(m) * C), sn(std::size_t(m) * C),
            g(std::size_t(m + 1) * C), y(std::size_t(m) * C), z(std::size_t(m + 1) * C), dots(C);
        auto H = [&](int i, int k, std::size_t c) -> double& { return h[(std::size_t(i) * m + k) * C + c]; };
        int it = 0;
        while (it < max_iter_) {
            channel_dots(r, r, C, dots.data(), opt_.threads, partial_);
            for (std::size_t c = 0; c < C; ++c) {
                const double beta = std::sqrt(dots[c]);
                g[c] = beta;
                dots[c] = beta > 0 ? 1.0 / beta : 0.0;
            }
            channel_axpy(dots.data(), r, 0.0, v[0], C, opt_.threads);
            int k = 0;
            bool done = false;
            for (; k < m && it < max_iter_ && !done; ++k) {
                sys_.multiply(v[std::size_t(k)], w, opt_.threads);
                ++report_.operator_applications;
                for (int i = 0; i <= k; ++i) {  // modified Gram-Schmidt
                    channel_dots(w, v[std::size_t(i)], C, dots.data(), opt_.threads, partial_);
                    for (std::size_t c = 0; c < C; ++c) {
                        H(i, k, c) = dots[c];
                        dots[c] = -dots[c];
                    }
                    channel_axpy(dots.data(), v[std::size_t(i)], 1.0, w, C, opt_.threads);
                }
                channel_dots(w, w, C, dots.data(), opt_.threads, partial_);
                for (std::size_t c = 0; c < C; ++c) {
                    const double norm = std::sqrt(dots[c]);
                    H(k + 1, k, c) = norm;
                    dots[c] = norm > 0 ? 1.0 / norm : 0.0;
                }
                channel_axpy(dots.data(), w, 0.0, v[std::size_t(k + 1)], C, opt_.threads);
                for (std::size_t c = 0; c < C; ++c) {
                    for (int i = 0; i < k; ++i) {  // earlier rotations on the new column
                        const double a = H(i, k, c), b = H(i + 1, k, c);
                        H(i, k, c) = cs[std::size_t(i) * C + c] * a + sn[std::size_t(i) * C + c] * b;
                        H(i + 1, k, c) = -sn[std::size_t(i) * C + c] * a + cs[std::size_t(i) * C + c] * b;
                    }
                    const double a = H(k, k, c), b = H(k + 1, k, c), rho = std::hypot(a, b);
                    const double cc = rho > 0 ? a / rho : 1.0, ss = rho > 0 ? b / rho : 0.0;
                    cs[std::size_t(k) * C + c] = cc;
                    sn[std::size_t(k) * C + c] = ss;
                    H(k, k, c) = rho;
                    H(k + 1, k, c) = 0.0;
                    g[std::size_t(k + 1) * C + c] = -ss * g[std::size_t(k) * C + c];
                    g[std::size_t(k) * C + c] *= cc;
                    // The residual's coordinates in V: the rotations undone on g_{k+1} e_{k+1}.
                    z[std::size_t(k + 1) * C + c] = g[std::size_t(k + 1) * C + c];
                    for (int i = k; i >= 0; --i) {
                        const double top = 0.0, bottom = z[std::size_t(i + 1) * C + c];
                        z[std::size_t(i) * C + c] = cs[std::size_t(i) * C + c] * top - sn[std::size_t(i) * C + c] * bottom;
                        z[std::size_t(i + 1) * C + c] = sn[std::size_t(i) * C + c] * top + cs[std::size_t(i) * C + c] * bottom;
                    }
                }
                channel_combine(z.data(), v.data(), std::size_t(k + 2), 0.0, r, C, opt_.threads);
                done = record(++it, r);
            }
            // x += V y with R y = g.
            for (std::size_t c = 0; c < C; ++c)
                for (int i = k - 1; i >= 0; --i) {
                    double sum = g[std::size_t(i) * C + c];
                    for (int j = i + 1; j < k; ++j) sum -= H(i, j, c) * y[std::size_t(j) * C + c];
                    y[std::size_t(i) * C + c] = H(i, i, c) != 0 ? sum / H(i, i, c) : 0.0;
                }
            channel_combine(y.data(), v.data(), std::size_t(k), 1.0, x, C, opt_.threads);
            if (done) break;
            r = residual(x);  // restart from the true residual
        }
        return x;
    }

    std::vector<double> cgls(std::vector<double>& x, std::vector<double>& r) {
        const std::size_t C = std::size_t(sys_.channels());
        std::vector<double> s, q;
        sys_.multiply_transpose(r, s, opt_.threads);
        ++report_.operator_applications;
        std::vector<double> p = s;
        std::vector<double> gamma(C), next(C), delta(C);
        channel_dots(s, s, C, gamma.data(), opt_.threads, partial_);
        for (int it = 1; it <= max_iter_; ++it) {
            sys_.multiply(p, q, opt_.threads);
            ++report_.operator_applications;
            channel_dots(q, q, C, delta.data(), opt_.threads, partial_);
            for (std::size_t c = 0; c < C; ++c) delta[c] = delta[c] > 0 ? gamma[c] / delta[c] : 0.0;
            channel_axpy(delta.data(), p, 1.0, x, C, opt_.threads);
            for (std::size_t c = 0; c < C; ++c) delta[c] = -delta[c];
            channel_axpy(delta.data(), q, 1.0, r, C, opt_.threads);
            if (record(it, r)) break;
            sys_.multiply_transpose(r, s, opt_.threads);
            ++report_.operator_applications;
            channel_dots(s, s, C, next.data(), opt_.threads, partial_);
            for (std::size_t c = 0; c < C; ++c) {
                gamma[c] = gamma[c] > 0 ? next[c] / gamma[c] : 0.0;  // beta, for the update
                std::swap(gamma[c], next[c]);
            }
            for (std::size_t i = 0; i < x.size(); i += C)
                for (std::size_t c = 0; c < C; ++c) p[i + c] = s[i + c] + next[c] * p[i + c];
        }
        return x;
    }

    const LinearSystem& sys_;
    const MakeOptions& opt_;
    MakeMethod method_;
    double range_;
    MakeReport& report_;
    int max_iter_;
    double best_ = std::numeric_limits<double>::infinity();
    int best_at_ = 0;
    std::vector<double> partial_;  // channel_dots' scratch
};

void check_options(const Image& pixels, const MakeOptions& opt) {
    if (opt.model != DisplayModel::Area && opt.model != DisplayModel::Paper)
        throw Error("make model must be Area or Paper");
    if (opt.filter != RenderFilter::Box && opt.filter != RenderFilter::Tent)
        throw Error("make filter must be Box or Tent");
    if (opt.method != MakeMethod::Gmres && opt.method != MakeMethod::ConjugateGradient &&
        opt.method != MakeMethod::Paper)
        throw Error("make method must be Gmres, ConjugateGradient or Paper");
    if (pixels.sample_count() == 0) throw Error("make needs pixels, got an empty image");
    if (!(opt.tolerance > 0.0) || !std::isfinite(opt.tolerance))
        throw Error("make tolerance must be positive and finite, got " + std::to_string(opt.tolerance));
    if (opt.max_iterations < 0)
        throw Error("make max_iterations must be 0 (the method's default) or more, got " +
                    std::to_string(opt.max_iterations));
    if (!(opt.step > 0.0 && opt.step < 2.0))
        throw Error("make step (the paper's lambda) must lie in (0, 2), got " + std::to_string(opt.step));
    detail::check_finite_pixels(pixels.samples(), std::size_t(pixels.width()), std::size_t(pixels.height()),
                                std::size_t(pixels.channels()), "make");
}

double value_range(const Image& pixels) {
    const float* s = pixels.samples();
    const std::size_t n = pixels.sample_count() * std::size_t(pixels.channels());
    const auto mm = std::minmax_element(s, s + n);
    const double range = double(*mm.second) - double(*mm.first);
    return range > 0.0 ? range : 1.0;
}

double max_magnitude(const Image& img) {
    const float* s = img.samples();
    double m = 0.0;
    for (std::size_t i = 0; i < img.sample_count() * std::size_t(img.channels()); ++i)
        m = std::max(m, double(std::abs(s[i])));
    return m;
}

// max |D(samples) - P| over the value range: the residual of what make returns. Infinite
// when the display is not finite.
double shown_residual(const LinearSystem& sys, const Image& samples, const Image& pixels, double range,
                      int threads) {
    std::vector<float> shown(pixels.sample_count() * std::size_t(pixels.channels()));
    sys.display(samples.samples(), shown.data(), threads);
    double worst = 0.0;
    for (std::size_t i = 0; i < shown.size(); ++i) {
        const double d = std::abs(double(shown[i]) - double(pixels.samples()[i]));
        if (!std::isfinite(d)) return std::numeric_limits<double>::infinity();
        worst = std::max(worst, d);
    }
    return worst / range;
}

// Marks in `unseen` the wildest sample of `out` (non-finite, or farthest beyond `limit`
// in a channel) among those the band of boundary pixels holds, where the system can keep
// it; false when there is none.
bool pin_wildest_sample(const Image& out, double limit, const DisplayOperator& residue, std::vector<bool>& unseen) {
    if (unseen.empty()) unseen.assign(out.sample_count(), false);
    const std::size_t C = std::size_t(out.channels());
    std::size_t wildest = 0;
    double worst = limit;
    for (std::size_t i = 0; i < residue.rows(); ++i) {
        const std::uint32_t q = residue.row_pixel(i);
        if (unseen[q]) continue;
        const float* v = out.samples() + std::size_t(q) * C;
        for (std::size_t c = 0; c < C; ++c) {
            const double m = std::isfinite(v[c]) ? std::abs(double(v[c])) : INFINITY;
            if (m > worst) worst = m, wildest = q;
        }
    }
    if (!(worst > limit)) return false;
    unseen[wildest] = true;
    return true;
}

}  // namespace

int default_max_iterations(MakeMethod method) { return method == MakeMethod::Paper ? 20000 : 2000; }

std::string method_name(MakeMethod method) {
    switch (method) {
        case MakeMethod::Paper: return "paper";
        case MakeMethod::ConjugateGradient: return "cg";
        default: return "gmres";
    }
}

MakeMethod parse_method(const std::string& name) {
    for (MakeMethod m : {MakeMethod::Gmres, MakeMethod::ConjugateGradient, MakeMethod::Paper})
        if (name == method_name(m)) return m;
    throw Error("method must be \"gmres\", \"cg\" or \"paper\", got \"" + name + "\"");
}

void make(Image& dst, const Image& pixels, const MakeOptions& opt, MakeReport* report_out) {
    check_options(pixels, opt);
    const auto t0 = std::chrono::steady_clock::now();
    MakeReport report;
    report.method = opt.method;
    // Under the model Paper D = I + R, and the operator's rows hold R. Under Area the
    // Krylov methods solve for F S on the band (area_system.hpp); the paper's iteration (a
    // fixed step on S itself) takes the samples as the unknowns of D = F + R. Both keep
    // the samples D does not see at their pixel values.
    const DisplayOperator residue(pixels, opt.filter, opt.supersample, opt.threads, DisplayModel::Paper);
    std::vector<bool> unseen;
    std::unique_ptr<DisplayOperator> whole;  // D - I under Area, sample by sample
    if (opt.model == DisplayModel::Area) {
        unseen = unseen_samples(residue, pixels, opt.filter);
        report.unseen_samples = std::size_t(std::count(unseen.begin(), unseen.end(), true));
        if (opt.method == MakeMethod::Paper)
            whole = std::make_unique<DisplayOperator>(pixels, opt.filter, opt.supersample, opt.threads,
                                                      DisplayModel::Area);
    }
    std::unique_ptr<LinearSystem> sys;
    if (whole)
        sys = std::make_unique<BandSystem>(*whole, pixels, unseen);
    else if (opt.model == DisplayModel::Area)
        sys = std::make_unique<AreaSystem>(residue, pixels, opt.filter, opt.threads, unseen);
    else if (residue.rows() > 0)
        sys = std::make_unique<BandSystem>(residue, pixels);
    Image out = pixels;
    out.set_model(opt.model);
    const double range = value_range(pixels);
    if (sys) {
        report.unknowns = opt.model == DisplayModel::Area ? pixels.sample_count() - report.unseen_samples
                                                          : sys->size();
        const std::vector<double> x =
            sys->size() > 0 ? Solver(*sys, opt, opt.method, range, report).solve() : sys->start();
        sys->samples(x, out, opt.threads);
        report.final_residual = shown_residual(*sys, out, pixels, range, opt.threads);
        // A solve short of the pixels whose samples went far beyond them chased a direction
        // D hardly sees (a sliver of a region few supersamples fall in), and enlarged it
        // shows wild: its wildest sample is kept at its pixel value, as unseen ones are, and
        // the rest solved again (pinning every wild one kept pixels from being shown).
        const double wild = kFarOff * std::max(max_magnitude(pixels), range);
        for (int round = 0; round < kWildRounds && opt.model == DisplayModel::Area && !whole && sys->size() > 0;
             ++round) {
            if (!(report.final_residual > opt.tolerance) || !pin_wildest_sample(out, wild, residue, unseen)) break;
            sys = std::make_unique<AreaSystem>(residue, pixels, opt.filter, opt.threads, unseen);
            MakeReport again;
            sys->samples(Solver(*sys, opt, opt.method, range, again).solve(), out, opt.threads);
            report.final_residual = shown_residual(*sys, out, pixels, range, opt.threads);
            report.operator_applications += again.operator_applications;
            report.residuals.insert(report.residuals.end(), again.residuals.begin() + 1, again.residuals.end());
            report.unseen_samples = std::size_t(std::count(unseen.begin(), unseen.end(), true));
            report.unknowns = pixels.sample_count() - report.unseen_samples;
        }
        // GMRES sent off by a D so near singular that the display overflowed: least
        // squares from the start (CGLS) leave the directions D hardly sees where they began.
        if (!std::isfinite(report.final_residual) && opt.method == MakeMethod::Gmres && sys->size() > 0) {
            MakeReport second;
            second.method = MakeMethod::ConjugateGradient;
            sys->samples(Solver(*sys, opt, second.method, range, second).solve(), out, opt.threads);
            report.final_residual = shown_residual(*sys, out, pixels, range, opt.threads);
            report.operator_applications += second.operator_applications;
            report.method = second.method;
            // Its iterations follow the first solve's (its residual at the start is the first's).
            report.residuals.insert(report.residuals.end(), second.residuals.begin() + 1, second.residuals.end());
        }
        if (report.residuals.empty()) report.residuals.push_back(report.final_residual);
    } else {
        report.residuals.push_back(0.0);
    }
    // Reached when the returned float samples show the pixels to the tolerance, or to the
    // float rounding of a display of samples as large as these (bounded: rounding is no
    // excuse for a display far off).
    const double rounding = std::min(kMaxRounding, 4e-7 * std::max(max_magnitude(out), max_magnitude(pixels)) / range);
    report.converged = report.final_residual <= opt.tolerance + rounding;
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    dst = std::move(out);
    if (report_out) *report_out = std::move(report);
}

Image make(const Image& pixels, const MakeOptions& opt, MakeReport* report) {
    Image out;
    make(out, pixels, opt, report);
    return out;
}

}  // namespace bixels
