// The boundary's corridors and their shortest closed paths, natively: the same walk and the same funnel as the
// pure path in medialedit/core/raster/lattice.py (walk_corridor, shortest_closed_path), step for step, so
// that both give identical polygons.
#include "native.hpp"

#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <stdexcept>
#include <vector>

namespace medialedit {

namespace {

// One bit per lattice point: the left ends of the horizontal portals already walked.
class Bits {
public:
    explicit Bits(std::size_t n) : words_((n + 63) / 64, 0) {}
    bool get(std::int64_t k) const { return (words_[k >> 6] >> (k & 63)) & 1U; }
    void set(std::int64_t k) { words_[k >> 6] |= std::uint64_t(1) << (k & 63); }

private:
    std::vector<std::uint64_t> words_;
};

// The pixels of a padded mask (one background pixel all round), by flat index row * wp + col.
struct PaddedPixels {
    const std::uint8_t* pix;
    std::uint8_t at(std::int64_t k, std::int64_t, std::int64_t) const { return pix[k]; }
};

// The same pixels read from the mask itself (h x w, 0/1, C order), the padding virtual: no padded copy of the
// image is made. The walk tells the row of every index it reads (it moves by known offsets).
struct MaskPixels {
    const std::uint8_t* mask;
    std::int64_t h, w, wp;
    // padded index k in row r, whose first index is base = r * wp: mask index (r - 1) * w + (k - base - 1)
    std::uint8_t at(std::int64_t k, std::int64_t r, std::int64_t base) const {
        if (static_cast<std::uint64_t>(r - 1) >= static_cast<std::uint64_t>(h) ||
            static_cast<std::uint64_t>(k - base - 1) >= static_cast<std::uint64_t>(w)) {
            return 0;
        }
        return mask[k - wp - 2 * r + 1];
    }
};

// The row change of a lattice offset (one of the eight neighbours of a point).
std::int64_t row_step(std::int64_t off) { return off > 1 ? 1 : off < -1 ? -1 : 0; }

// Walk the corridor through portal (b, w), appending its portals; marks the left ends of horizontal portals.
// rb is the row of b (wp > 2, so that an offset of more than one is a step down a row).
template <class Pixels>
void walk(const Pixels pix, std::int64_t wp, std::int64_t b, std::int64_t w, std::int64_t rb, Bits& seen,
          std::vector<std::int64_t>& bs, std::vector<std::int64_t>& ws) {
    const std::int64_t b0 = b, w0 = w;
    std::int64_t base = rb * wp;
    bs.push_back(b);
    ws.push_back(w);
    while (true) {
        const std::int64_t d = w - b;
        std::int64_t off;
        // The third point of the triangle on the left of b -> w, as an offset from b (see lattice.py).
        if (d == 1) off = wp + 1;
        else if (d == -1) off = -wp - 1;
        else if (d == wp) off = -1;
        else if (d == -wp) off = 1;
        else if (d == wp + 1) off = wp;
        else if (d == -wp - 1) off = -wp;
        else if (d == wp - 1) off = -1;
        else if (d == 1 - wp) off = 1;
        else throw std::runtime_error("corridors: a portal is not a lattice edge");
        const std::int64_t step = row_step(off);
        std::int64_t t = b + off, rt = rb + step, bt = base + step * wp;
        if (d == 1) seen.set(b);
        else if (d == -1) seen.set(w);
        else if ((d == wp || d == -wp) && pix.at(t, rt, bt) == 0) {
            const std::int64_t down = row_step(d);
            if (pix.at(t + d, rt + down, bt + down * wp)) {
                t += d;
                rt += down;
                bt += down * wp;
            }
        }
        if (pix.at(t, rt, bt)) {
            b = t;
            rb = rt;
            base = bt;
        } else {
            w = t;
        }
        if (b == b0 && w == w0) return;
        bs.push_back(b);
        ws.push_back(w);
    }
}

IntArray to_array(const std::vector<std::int64_t>& v, py::ssize_t cols) {
    IntArray out({static_cast<py::ssize_t>(v.size()) / cols, cols});
    std::copy(v.begin(), v.end(), out.mutable_data());
    return out;
}

struct Pt {
    std::int64_t x, y;
    bool operator==(const Pt& o) const { return x == o.x && y == o.y; }
    bool operator!=(const Pt& o) const { return !(*this == o); }
};

std::int64_t cross(Pt a, Pt u, Pt v) { return (u.x - a.x) * (v.y - a.y) - (u.y - a.y) * (v.x - a.x); }

// The funnel over the portals [start, stop) with black ends bl and white ends wh (image coordinates).
void funnel(const std::vector<Pt>& bl, const std::vector<Pt>& wh, std::int64_t start, std::int64_t stop,
            bool start_black, std::vector<Pt>& path) {
    const std::vector<Pt>& side = start_black ? bl : wh;
    const Pt e = side[start];
    std::int64_t lo = start, hi = stop;
    while (lo < stop && side[lo] == e) ++lo;
    while (hi > lo && side[hi - 1] == e) --hi;
    const std::int64_t m = hi - lo + 1;  // portals lo..hi-1, then the start point as a degenerate portal
    auto L = [&](std::int64_t i) { return i < m - 1 ? bl[lo + i] : e; };
    auto R = [&](std::int64_t i) { return i < m - 1 ? wh[lo + i] : e; };
    const std::size_t first = path.size();
    path.push_back(e);
    Pt apex = e, pl = e, pr = e;
    std::int64_t li = -1, ri = -1, i = 0;
    while (i < m) {
        Pt q = R(i);
        if (q != pr && cross(apex, pr, q) >= 0) {
            if (pl == apex || cross(apex, pl, q) < 0) {
                pr = q;
                ri = i;
            } else {
                apex = pl;
                path.push_back(apex);
                i = li + 1;
                pr = apex;
                ri = li;
                continue;
            }
        }
        q = L(i);
        if (q != pl && cross(apex, pl, q) <= 0) {
            if (pr == apex || cross(apex, pr, q) > 0) {
                pl = q;
                li = i;
            } else {
                apex = pr;
                path.push_back(apex);
                i = ri + 1;
                pl = apex;
                li = ri;
                continue;
            }
        }
        ++i;
    }
    if (path.size() - first > 1 && path.back() == e) path.pop_back();
}

}  // namespace

py::tuple corridors(const ByteArray& padded) {
    if (padded.ndim() != 2 || padded.shape(1) < 2) throw std::invalid_argument("corridors: a padded 2-D mask");
    const std::int64_t hp = padded.shape(0), wp = padded.shape(1);
    const std::uint8_t* pix = padded.data();
    // the walk reads the padded pixels without bounds checks: the border must be background
    for (std::int64_t c = 0; c < wp; ++c) {
        if (pix[c] || pix[(hp - 1) * wp + c]) throw std::invalid_argument("corridors: the padding must be 0");
    }
    for (std::int64_t r = 0; r < hp; ++r) {
        if (pix[r * wp] || pix[r * wp + wp - 1]) throw std::invalid_argument("corridors: the padding must be 0");
    }
    Bits seen(static_cast<std::size_t>(hp * wp));
    std::vector<std::int64_t> bs, ws, table;
    {
        py::gil_scoped_release release;
        for (std::int64_t r = 0; r < hp; ++r) {
            const std::int64_t row = r * wp, stop = row + wp - 1;
            for (std::int64_t s = row; s < stop; ++s) {
                // eight pixels at a time where nothing changes (most of the image)
                while (s + 9 <= stop + 1) {
                    std::uint64_t here, next;
                    std::memcpy(&here, pix + s, 8);
                    std::memcpy(&next, pix + s + 1, 8);
                    if (here != next) break;
                    s += 8;
                }
                if (s >= stop) break;
                if ((pix[s] != 0) == (pix[s + 1] != 0) || seen.get(s)) continue;  // any non-zero byte is black
                const bool outer = pix[s + 1] != 0;
                const std::int64_t b = outer ? s + 1 : s, w = outer ? s : s + 1;
                const auto first = static_cast<std::int64_t>(bs.size());
                walk(PaddedPixels{pix}, wp, b, w, r, seen, bs, ws);
                table.insert(table.end(), {first, static_cast<std::int64_t>(bs.size()), outer ? 1 : 0, b});
            }
        }
    }
    return py::make_tuple(to_array(bs, 1).reshape({static_cast<py::ssize_t>(bs.size())}),
                          to_array(ws, 1).reshape({static_cast<py::ssize_t>(ws.size())}), to_array(table, 4));
}

// The first column c' >= c (c >= 1) of a mask row whose byte differs from the one on its left, or w when there
// is none: most of an image does not change, so this runs sixteen pixels per comparison where it can. (Two
// different non-zero bytes are both black: the caller tests the colours.)
static std::int64_t next_change(const std::uint8_t* row, std::int64_t c, std::int64_t w) {
#if defined(__SSE2__)
    while (c + 32 <= w) {
        const __m128i a0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + c - 1));
        const __m128i b0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + c));
        const __m128i a1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + c + 15));
        const __m128i b1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + c + 16));
        const unsigned same0 = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(a0, b0)));
        const unsigned same1 = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(a1, b1)));
        const unsigned diff = ~(same0 | (same1 << 16));
        if (diff) return c + __builtin_ctz(diff);
        c += 32;
    }
#endif
    while (c + 8 <= w) {
        std::uint64_t here, next;
        std::memcpy(&here, row + c - 1, 8);
        std::memcpy(&next, row + c, 8);
        if (here != next) break;
        c += 8;
    }
    while (c < w && row[c - 1] == row[c]) ++c;
    return c;
}

void scan_mask(const std::uint8_t* m, std::int64_t h, std::int64_t w, std::vector<std::int64_t>& bs,
               std::vector<std::int64_t>& ws, std::vector<std::int64_t>& table) {
    const std::int64_t wp = w + 2, hp = h + 2;
    const MaskPixels pix{m, h, w, wp};
    Bits seen(static_cast<std::size_t>(hp * wp));
    // rows 1..h of the padded frame; column c compares padded pixels c and c + 1, i.e. mask columns c - 1 and c,
    // with the padding's zero before column 0 and after column w - 1 (rows 0 and h + 1 are empty)
    for (std::int64_t r = 1; r <= h && w > 0; ++r) {
        const std::uint8_t* row = m + (r - 1) * w;
        const std::int64_t base = r * wp;
        auto portal = [&](std::int64_t c, bool outer) {
            const std::int64_t s = base + c;
            if (seen.get(s)) return;
            const std::int64_t b = outer ? s + 1 : s, wt = outer ? s : s + 1;
            const auto first = static_cast<std::int64_t>(bs.size());
            walk(pix, wp, b, wt, r, seen, bs, ws);
            table.insert(table.end(), {first, static_cast<std::int64_t>(bs.size()), outer ? 1 : 0, b});
        };
        if (row[0]) portal(0, true);
        for (std::int64_t c = next_change(row, 1, w); c < w; c = next_change(row, c + 1, w)) {
            if ((row[c - 1] != 0) != (row[c] != 0)) portal(c, row[c] != 0);  // any non-zero byte is black
        }
        if (row[w - 1]) portal(w, false);
    }
}

py::tuple mask_corridors(const ByteArray& mask) {
    if (mask.ndim() != 2) throw std::invalid_argument("mask_corridors: a 2-D 0/1 mask");
    std::vector<std::int64_t> bs, ws, table;
    {
        py::gil_scoped_release release;
        scan_mask(mask.data(), mask.shape(0), mask.shape(1), bs, ws, table);
    }
    return py::make_tuple(to_array(bs, 1).reshape({static_cast<py::ssize_t>(bs.size())}),
                          to_array(ws, 1).reshape({static_cast<py::ssize_t>(ws.size())}), to_array(table, 4));
}

void shortest_paths(const std::int64_t* pb, const std::int64_t* pw, std::int64_t n, std::int64_t wp,
                    const std::int64_t* pt, std::int64_t K, std::vector<std::int64_t>& points,
                    std::vector<std::int64_t>& offsets) {
    std::vector<Pt> bl(n), wh(n), path;
    // flat index -> (column, row) without an integer division per point: the quotient from a double product,
    // corrected by one either way (exact while indices stay far below 2**52)
    const double inv = 1.0 / static_cast<double>(wp);
    auto image_point = [wp, inv](std::int64_t k) {
        std::int64_t q = static_cast<std::int64_t>(static_cast<double>(k) * inv);
        std::int64_t r = k - q * wp;
        if (r < 0) {
            --q;
            r += wp;
        } else if (r >= wp) {
            ++q;
            r -= wp;
        }
        return Pt{r - 1, q - 1};
    };
    for (std::int64_t i = 0; i < n; ++i) {
        bl[i] = image_point(pb[i]);
        wh[i] = image_point(pw[i]);
    }
    offsets.assign(1, 0);
    for (std::int64_t k = 0; k < K; ++k) {
        funnel(bl, wh, pt[4 * k], pt[4 * k + 1], pt[4 * k + 2] != 0, path);
        offsets.push_back(static_cast<std::int64_t>(path.size()));
    }
    points.resize(2 * path.size());
    for (std::size_t i = 0; i < path.size(); ++i) {
        points[2 * i] = path[i].x;
        points[2 * i + 1] = path[i].y;
    }
}

py::tuple closed_paths(const IntArray& bflat, const IntArray& wflat, std::int64_t wp, const IntArray& table) {
    if (bflat.ndim() != 1 || wflat.ndim() != 1 || bflat.shape(0) != wflat.shape(0) || wp < 2) {
        throw std::invalid_argument("closed_paths: bflat and wflat must be flat arrays of one length");
    }
    if (table.ndim() != 2 || table.shape(1) != 4) throw std::invalid_argument("closed_paths: a (K, 4) table");
    const std::int64_t n = bflat.shape(0), K = table.shape(0);
    const std::int64_t* pt = table.data();
    for (std::int64_t k = 0; k < K; ++k) {
        if (pt[4 * k] < 0 || pt[4 * k] >= pt[4 * k + 1] || pt[4 * k + 1] > n) {
            throw std::invalid_argument("closed_paths: a corridor's portal range is out of bounds");
        }
    }
    std::vector<std::int64_t> points, offsets;
    {
        py::gil_scoped_release release;
        shortest_paths(bflat.data(), wflat.data(), n, wp, pt, K, points, offsets);
    }
    return py::make_tuple(to_array(points, 2), to_array(offsets, 1).reshape({static_cast<py::ssize_t>(offsets.size())}));
}

}  // namespace medialedit
