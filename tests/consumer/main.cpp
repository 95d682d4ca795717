// Builds a 3 x 3 bixel image with one cut edge and prints its values at the points given on
// the command line as x,y pairs, one value per line.
#include <bixels/evaluate.hpp>

#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
    bixels::Image img(3, 3, 1);
    for (int k = 0; k < 9; ++k) img.samples()[k] = float(k * k);
    // Cut the edge (1,1)-(2,1); the point on the paper's 1/8 grid, as the image's codes have it.
    img.set_code(1, 1, bixels::Code::make(true, false, 2, 5, img.point_bits()));
    for (int a = 1; a + 1 < argc; a += 2) {
        float v;
        bixels::evaluate(img, std::atof(argv[a]), std::atof(argv[a + 1]), &v);
        std::printf("%.7g\n", v);
    }
    return 0;
}
