// The display of a bixel image (spec section 6) at one screen pixel, for bixels view.
// The residue polynomials come from the C++ core (view_tables.hpp: the patch code render
// uses); this shader chooses each point's region (spec section 4, as tile.cpp's
// region_at) and filters: the boundary-free bilinear part exactly over the pixel's
// footprint, the residue from Q x Q supersamples where the footprint meets a boundary tile.
// The page prepends the #defines: CHANNELS, HEADER_TEXELS, MAX_REGIONS, Q, MAX_AXIS.
precision highp float;
precision highp int;
precision highp isampler2D;

uniform sampler2D u_samples;   // W x H, CHANNELS floats per texel
uniform isampler2D u_tiles;    // (W-1) x (H-1): record index, -1 for a tile with no cut side
uniform sampler2D u_records;   // records of TEXELS texels, u_record_width texels a row
uniform ivec2 u_size;          // W, H
uniform int u_record_width;
uniform vec2 u_canvas;         // canvas size in device pixels
uniform vec2 u_centre;         // the sample point at the canvas centre
uniform float u_zoom;          // screen pixels per sample
uniform bool u_paper;          // the model paper: the bilinear part at the pixel centre
uniform bool u_srgb;           // linear to sRGB
uniform bool u_boundaries;     // draw the boundary graph
uniform float u_split;         // the divider's screen column: left of it no boundaries; < 0: none

out vec4 out_colour;

const int TEXELS = HEADER_TEXELS + MAX_REGIONS * CHANNELS;

vec4 record_texel(int record, int k) {
    int t = record * TEXELS + k;
    return texelFetch(u_records, ivec2(t % u_record_width, t / u_record_width), 0);
}

vec3 sample_at(int x, int y) {
    vec4 s = texelFetch(u_samples, ivec2(x, y), 0);
    return CHANNELS == 1 ? s.rrr : s.rgb;
}

// evaluate.hpp's locate_axis: the clamped coordinate as cell and fraction.
void locate_axis(float p, int size, out int cell, out float frac) {
    if (size < 2) { cell = 0; frac = 0.0; return; }
    p = clamp(p, 0.0, float(size - 1));
    cell = min(int(p), size - 2);
    frac = p - float(cell);
}

vec3 bilinear_at(vec2 p) {
    int cx, cy;
    float fx, fy;
    locate_axis(p.x, u_size.x, cx, fx);
    locate_axis(p.y, u_size.y, cy, fy);
    int x1 = min(cx + 1, u_size.x - 1), y1 = min(cy + 1, u_size.y - 1);
    return mix(mix(sample_at(cx, cy), sample_at(x1, cy), fx),
               mix(sample_at(cx, y1), sample_at(x1, y1), fx), fy);
}

// The integral of a unit hat centred at 0 from -infinity to t.
float hat_integral(float t) {
    if (t <= -1.0) return 0.0;
    if (t <= 0.0) return 0.5 * (t + 1.0) * (t + 1.0);
    if (t <= 1.0) return 1.0 - 0.5 * (1.0 - t) * (1.0 - t);
    return 1.0;
}

// Sample i's weight in the box average over [a, b] of the clamped linear interpolant of an
// axis of `size` samples (bilinear_axis.hpp): the hat's integral, the end samples also
// taking the footprint beyond the ends.
float axis_weight(int i, float a, float b, int size) {
    float top = float(size - 1);
    if (size < 2) return 1.0;
    float w = hat_integral(min(b, top) - float(i)) - hat_integral(max(a, 0.0) - float(i));
    if (min(b, top) <= max(a, 0.0)) w = 0.0;
    if (i == 0) w += max(0.0, min(b, 0.0) - a);
    if (i == size - 1) w += max(0.0, b - max(a, top));
    return w / (b - a);
}

// The bilinear part averaged over the footprint [lo, hi]: exactly when it covers at most
// MAX_AXIS samples per axis, else from 8 x 8 points (a far zoomed-out view).
vec3 bilinear_box(vec2 lo, vec2 hi) {
    ivec2 first = clamp(ivec2(floor(lo)), ivec2(0), u_size - 1);
    ivec2 last = clamp(ivec2(ceil(hi)), ivec2(0), u_size - 1);
    ivec2 n = last - first + 1;
    vec3 sum = vec3(0.0);
    if (n.x > MAX_AXIS || n.y > MAX_AXIS) {
        for (int j = 0; j < 8; ++j)
            for (int i = 0; i < 8; ++i)
                sum += bilinear_at(mix(lo, hi, (vec2(i, j) + 0.5) / 8.0));
        return sum / 64.0;
    }
    float wx[MAX_AXIS];  // the column weights, the same for every row
    for (int i = 0; i < MAX_AXIS; ++i) {
        if (i >= n.x) break;
        wx[i] = axis_weight(first.x + i, lo.x, hi.x, u_size.x);
    }
    for (int j = 0; j < MAX_AXIS; ++j) {
        if (j >= n.y) break;
        int y = first.y + j;
        float wy = axis_weight(y, lo.y, hi.y, u_size.y);
        if (wy == 0.0) continue;
        vec3 row = vec3(0.0);
        for (int i = 0; i < MAX_AXIS; ++i) {
            if (i >= n.x) break;
            if (wx[i] != 0.0) row += wx[i] * sample_at(first.x + i, y);
        }
        sum += wy * row;
    }
    return sum;
}

// tile.cpp's exit_parameter: where the ray from the boundary point through d leaves the tile.
float exit_parameter(vec2 bp, vec2 d) {
    vec2 dd = d - bp;
    const float inf = 1e30;
    float tx = dd.x > 0.0 ? (1.0 - bp.x) / dd.x : (dd.x < 0.0 ? -bp.x / dd.x : inf);
    float ty = dd.y > 0.0 ? (1.0 - bp.y) / dd.y : (dd.y < 0.0 ? -bp.y / dd.y : inf);
    if (tx == inf && ty == inf) return 0.0;
    if (tx < ty) {
        float y = bp.y + dd.y * tx;
        return dd.x > 0.0 ? 1.0 + y : 3.0 + (1.0 - y);
    }
    float x = bp.x + dd.x * ty;
    return dd.y > 0.0 ? 2.0 + (1.0 - x) : x;
}

float relative_parameter(float p, int side) {
    float q = p - float(side);
    if (q < -1.0) q += 4.0;
    if (q >= 3.0) q -= 4.0;
    return q;
}

// The region slot (view_tables.hpp) of tile-local point d, or -1 where the residue is zero.
int region_slot(int record, vec2 d) {
    vec4 head = record_texel(record, 0);
    vec4 crossing = record_texel(record, 1);
    vec2 bp = head.xy;
    int cuts = int(head.z), count = int(head.w);
    float s = exit_parameter(bp, d);
    if (count == 1) {  // a dangling end
        int side = (cuts & 1) != 0 ? 0 : (cuts & 2) != 0 ? 1 : (cuts & 4) != 0 ? 2 : 3;
        bool near = side == 0 ? d.y < bp.y : side == 1 ? d.x > bp.x : side == 2 ? d.y > bp.y : d.x < bp.x;
        if (!near) return -1;
        return relative_parameter(s, side) < relative_parameter(crossing[side], side) ? 0 : 1;
    }
    int k = -1, n = 0;  // the sector: the last crossing at or before s, else the last one
    for (int side = 0; side < 4; ++side) {
        if ((cuts & (1 << side)) == 0) continue;
        if (crossing[side] <= s) k = n;
        ++n;
    }
    return k < 0 ? n - 1 : k;
}

// The residue at point p (sample coordinates).
vec3 residue_at(vec2 p) {
    int tx, ty;
    vec2 d;
    locate_axis(p.x, u_size.x, tx, d.x);
    locate_axis(p.y, u_size.y, ty, d.y);
    if (u_size.x < 2 || u_size.y < 2) return vec3(0.0);
    int record = texelFetch(u_tiles, ivec2(tx, ty), 0).r;
    if (record < 0) return vec3(0.0);
    int slot = region_slot(record, d);
    if (slot < 0) return vec3(0.0);
    vec4 x = vec4(1.0, d.x, d.y, d.x * d.y);
    int base = HEADER_TEXELS + slot * CHANNELS;
    if (CHANNELS == 1) return vec3(dot(record_texel(record, base), x));
    return vec3(dot(record_texel(record, base), x), dot(record_texel(record, base + 1), x),
                dot(record_texel(record, base + 2), x));
}

bool has_record(int tx, int ty) {
    return texelFetch(u_tiles, ivec2(tx, ty), 0).r >= 0;
}

// The residue averaged over Q x Q supersamples at the centres of equal slices of the
// footprint (filter_axis.hpp), skipped when no supersample lies in a boundary tile.
vec3 residue_box(vec2 lo, vec2 hi) {
    if (u_size.x < 2 || u_size.y < 2) return vec3(0.0);
    vec2 step = (hi - lo) / float(Q);
    vec2 first = lo + 0.5 * step, last = hi - 0.5 * step;
    ivec2 t0, t1;
    vec2 unused;
    locate_axis(first.x, u_size.x, t0.x, unused.x);
    locate_axis(first.y, u_size.y, t0.y, unused.y);
    locate_axis(last.x, u_size.x, t1.x, unused.x);
    locate_axis(last.y, u_size.y, t1.y, unused.y);
    if (t1.x - t0.x <= 1 && t1.y - t0.y <= 1 && !has_record(t0.x, t0.y) && !has_record(t1.x, t0.y) &&
        !has_record(t0.x, t1.y) && !has_record(t1.x, t1.y))
        return vec3(0.0);
    vec3 sum = vec3(0.0);
    for (int j = 0; j < Q; ++j)
        for (int i = 0; i < Q; ++i) sum += residue_at(first + step * vec2(i, j));
    return sum / float(Q * Q);
}

float distance_to_segment(vec2 p, vec2 a, vec2 b) {
    vec2 ab = b - a;
    float t = clamp(dot(p - a, ab) / max(dot(ab, ab), 1e-20), 0.0, 1.0);
    return length(p - a - t * ab);
}

// Distance in samples from p to the boundary graph near it (boundary_graph.hpp): each cut
// side's half-segment from its tile's point to the crossing, exits at the edge of the tile
// grid run on to half a sample beyond the outermost samples. Below zoom 0.5: not drawn.
float boundary_distance(vec2 p, float reach) {
    float best = 1e30;
    if (u_size.x < 2 || u_size.y < 2) return best;
    if (u_zoom < 0.5) return best;  // more than two tiles a pixel: not drawn
    // A tile's segments stay inside it (exits run on half a sample beyond the grid's edge).
    ivec2 lo = clamp(ivec2(floor(p - reach)), ivec2(0), u_size - 2);
    ivec2 hi = clamp(ivec2(floor(p + reach)), ivec2(0), u_size - 2);
    for (int ty = lo.y; ty <= hi.y; ++ty)
        for (int tx = lo.x; tx <= hi.x; ++tx) {
            int record = texelFetch(u_tiles, ivec2(tx, ty), 0).r;
            if (record < 0) continue;
            vec4 head = record_texel(record, 0);
            vec4 crossing = record_texel(record, 1);
            int cuts = int(head.z);
            vec2 origin = vec2(tx, ty);
            vec2 bp = origin + head.xy;
            for (int side = 0; side < 4; ++side) {
                if ((cuts & (1 << side)) == 0) continue;
                float c = crossing[side] - float(side);  // along the side, in walk order
                vec2 end = side == 0 ? vec2(c, 0.0) : side == 1 ? vec2(1.0, c) :
                           side == 2 ? vec2(1.0 - c, 1.0) : vec2(0.0, 1.0 - c);
                end += origin;
                if (side == 0 && ty == 0) end.y = -0.5;
                if (side == 1 && tx == u_size.x - 2) end.x = float(u_size.x) - 0.5;
                if (side == 2 && ty == u_size.y - 2) end.y = float(u_size.y) - 0.5;
                if (side == 3 && tx == 0) end.x = -0.5;
                best = min(best, distance_to_segment(p, bp, end));
            }
        }
    return best;
}

float srgb(float v) {
    v = clamp(v, 0.0, 1.0);
    return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}

void main() {
    // Screen pixel (u, v), counted from the top left, shows the footprint centred on
    // centre + ((u, v) + 0.5 - canvas / 2) / zoom.
    vec2 pixel = vec2(gl_FragCoord.x, u_canvas.y - gl_FragCoord.y);
    vec2 p = u_centre + (pixel - 0.5 * u_canvas) / u_zoom;
    vec2 size = vec2(u_size);
    if (any(lessThan(p, vec2(-0.5))) || any(greaterThanEqual(p, size - 0.5))) {
        // Outside the image: a checkerboard of 8-pixel squares.
        ivec2 check = ivec2(floor(pixel / 8.0));
        out_colour = vec4(vec3((check.x + check.y) % 2 == 0 ? 0.16 : 0.22), 1.0);
        return;
    }
    vec2 half_side = vec2(0.5 / u_zoom);
    vec2 lo = p - half_side, hi = p + half_side;
    bool plain = u_split >= 0.0 && pixel.x < u_split;
    vec3 value = u_paper ? bilinear_at(p) : bilinear_box(lo, hi);
    if (!plain) value += residue_box(lo, hi);
    vec3 shown = u_srgb ? vec3(srgb(value.r), srgb(value.g), srgb(value.b)) : clamp(value, 0.0, 1.0);
    if (u_boundaries) {
        float d = boundary_distance(p, 1.5 / u_zoom) * u_zoom;  // in screen pixels
        shown = mix(shown, vec3(1.0, 0.1, 0.8), clamp(1.25 - d, 0.0, 1.0));
    }
    if (u_split >= 0.0 && int(floor(pixel.x)) == int(u_split)) shown = vec3(1.0);  // the divider
    out_colour = vec4(shown, 1.0);
}
