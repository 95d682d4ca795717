#include "bixels/patch.hpp"

#include <cstring>

namespace bixels {

namespace {

// Basis coefficients of each corner's bilinear weight: the rows of the paper's W.
constexpr double kCornerBasis[4][4] = {
    {1, -1, -1, 1},  // A: (1-dx)(1-dy)
    {0, 1, 0, -1},   // B: dx(1-dy)
    {0, 0, 0, 1},    // C: dx dy
    {0, 0, 1, -1},   // D: (1-dx) dy
};

constexpr int x_partner(int k) { return k ^ 1; }      // A<->B, C<->D
constexpr int y_partner(int k) { return 3 - k; }      // A<->D, B<->C
constexpr int opposite(int k) { return (k + 2) & 3; }

class PatchBuilder {
public:
    PatchBuilder(const Image& img, int tx, int ty, PatchMatrix& m)
        : img_(img), tx_(tx), ty_(ty), m_(m) {
        std::memset(m_.coeff, 0, sizeof m_.coeff);
        m_.used = 0;
    }

    // Adds weight * (sample at offset) * basis polynomial.
    void add_poly(int ox, int oy, double weight, const double basis[4]) {
        if (weight == 0.0) return;
        const int n = neighbour_index(ox, oy);
        for (int b = 0; b < 4; ++b) m_.coeff[n][b] += weight * basis[b];
        m_.used |= std::uint16_t(1u << n);
    }
    // Adds weight * (sample of corner `source`) to the value at corner position `target`.
    void add(int target, int source, double weight) {
        add_poly(kCornerDX[source], kCornerDY[source], weight, kCornerBasis[target]);
    }
    // Adds weight * ext_x(K) (or ext_y) as the value at corner position `target`:
    // ext(K) = K + p(K, K_out) (K - K_out), the backward difference across the tile.
    void add_ext(int target, int k, bool along_x, double weight, const double* basis = nullptr) {
        const double* b = basis ? basis : kCornerBasis[target];
        int ox, oy;
        const bool p = out_path(k, along_x, ox, oy);
        add_poly(kCornerDX[k], kCornerDY[k], weight * (p ? 2.0 : 1.0), b);
        if (p) add_poly(ox, oy, -weight, b);
    }
    // Path bit p(K, K_out) and the offset of K_out: the sample one step beyond corner k,
    // away from its partner along the axis. 1 iff both are in the image and the sample
    // edge between them is intact.
    bool out_path(int k, bool along_x, int& ox, int& oy) const {
        ox = kCornerDX[k];
        oy = kCornerDY[k];
        const int kx = tx_ + ox, ky = ty_ + oy;
        if (along_x) {
            const int step = ox == 0 ? -1 : 1;
            ox += step;
            const int nx = kx + step;
            if (nx < 0 || nx >= img_.width()) return false;
            return img_.h_intact(step < 0 ? nx : kx, ky);
        }
        const int step = oy == 0 ? -1 : 1;
        oy += step;
        const int ny = ky + step;
        if (ny < 0 || ny >= img_.height()) return false;
        return img_.v_intact(kx, step < 0 ? ny : ky);
    }

private:
    const Image& img_;
    int tx_, ty_;
    PatchMatrix& m_;
};

void whole_tile(PatchBuilder& b) {
    for (int k = 0; k < 4; ++k) b.add(k, k, 1.0);
}

// Eq. 4: partners extrapolated from K, the opposite corner from both.
void one_corner(PatchBuilder& b, int k) {
    b.add(k, k, 1.0);
    b.add_ext(x_partner(k), k, true, 1.0);
    b.add_ext(y_partner(k), k, false, 1.0);
    const int o = opposite(k);
    b.add_ext(o, k, true, 1.0);
    b.add_ext(o, k, false, 1.0);
    b.add(o, k, -1.0);
}

// Eq. 6: each missing corner extrapolated from its own corner across the other axis.
void two_corners(PatchBuilder& b, unsigned corners) {
    for (int k = 0; k < 4; ++k) {
        if (!(corners & (1u << k))) continue;
        b.add(k, k, 1.0);
        const bool pair_is_x_partners = (corners & (1u << x_partner(k))) != 0;
        if (pair_is_x_partners)
            b.add_ext(y_partner(k), k, false, 1.0);
        else
            b.add_ext(x_partner(k), k, true, 1.0);
    }
}

// Spec's form of Eq. 7: M* is the mean of two extrapolations, each falling back on the
// parallel difference across the tile when its own path is cut.
void three_corners(PatchBuilder& b, int missing) {
    const int k = opposite(missing), l1 = x_partner(k), l2 = y_partner(k);
    b.add(k, k, 1.0);
    b.add(l1, l1, 1.0);
    b.add(l2, l2, 1.0);
    // Half of one estimate of the missing corner, through the neighbour l:
    // l + (p(l, l_out) ? l - l_out : other - K).
    const auto half_estimate = [&](int l, int other, bool x_axis) {
        int ox, oy;
        b.add(missing, l, 0.5);
        if (b.out_path(l, x_axis, ox, oy)) {
            b.add(missing, l, 0.5);
            b.add_poly(ox, oy, -0.5, kCornerBasis[missing]);
        } else {
            b.add(missing, other, 0.5);
            b.add(missing, k, -0.5);
        }
    };
    half_estimate(l2, l1, true);   // E1 = L2 + (p(L2, L2x_out) ? L2 - L2x_out : L1 - K)
    half_estimate(l1, l2, false);  // E2 = L1 + (p(L1, L1y_out) ? L1 - L1y_out : L2 - K)
}

// Eq. 8-9: near half of a dangling end, the part holding corner k of the cut side:
// P = P_ABCD + (ext(K) - L) * t * w_L, with t from 0 on the joint line to 1 on the side
// and w_L the other corner L's weight along the side.
void dangling_near(PatchBuilder& b, const TileGeometry& g, int side, int k) {
    whole_tile(b);
    const int l = (side + 1) % 4 == k ? side : (side + 1) % 4;
    // t as a + c*u and w_L as e + f*v, where one of u, v is dx and the other dy.
    double t0, t1, w0, w1;
    bool t_in_dx;
    switch (side) {
        case kAB: t0 = 1.0; t1 = -1.0 / g.bpy; t_in_dx = false; break;               // (yp-dy)/yp
        case kBC: t0 = -g.bpx / (1 - g.bpx); t1 = 1.0 / (1 - g.bpx); t_in_dx = true; break;
        case kCD: t0 = -g.bpy / (1 - g.bpy); t1 = 1.0 / (1 - g.bpy); t_in_dx = false; break;
        default: t0 = 1.0; t1 = -1.0 / g.bpx; t_in_dx = true; break;                  // (xp-dx)/xp
    }
    // w_L along the side: 1 at L, 0 at K; the side runs along the axis t does not.
    const int l_coord = t_in_dx ? kCornerDY[l] : kCornerDX[l];
    w0 = l_coord ? 0.0 : 1.0;
    w1 = l_coord ? 1.0 : -1.0;
    double poly[4];
    if (t_in_dx) {  // (t0 + t1 dx)(w0 + w1 dy)
        poly[0] = t0 * w0; poly[1] = t1 * w0; poly[2] = t0 * w1; poly[3] = t1 * w1;
    } else {        // (t0 + t1 dy)(w0 + w1 dx)
        poly[0] = t0 * w0; poly[1] = t0 * w1; poly[2] = t1 * w0; poly[3] = t1 * w1;
    }
    const bool along_x = side == kAB || side == kCD;
    b.add_ext(-1, k, along_x, 1.0, poly);
    b.add_poly(kCornerDX[l], kCornerDY[l], -1.0, poly);
}

int popcount4(unsigned m) { return (m & 1) + ((m >> 1) & 1) + ((m >> 2) & 1) + ((m >> 3) & 1); }

}  // namespace

void build_patch(const Image& img, int tx, int ty, const TileGeometry& g, const Region& region,
                 PatchMatrix& out) {
    PatchBuilder b(img, tx, ty, out);
    if (region.dangling) {
        dangling_near(b, g, region.side, region.corner);
        return;
    }
    switch (popcount4(region.corners)) {
        case 4: whole_tile(b); break;
        case 3: {
            int missing = 0;
            while (region.corners & (1u << missing)) ++missing;
            three_corners(b, missing);
            break;
        }
        case 2: two_corners(b, region.corners); break;
        default: {
            int k = 0;
            while (!(region.corners & (1u << k))) ++k;
            one_corner(b, k);
        }
    }
}

}  // namespace bixels
