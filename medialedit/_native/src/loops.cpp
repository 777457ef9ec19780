// The loops of the corridors' shortest closed paths, natively: the same cleaning, spike boxes, splitting and
// area signs as medialedit/core/raster/loops.py (corridor_loops) and medialedit/core/shape/rings.py
// (rings_kept, exact), pass for pass, so that both give the same loops and the same boxes. One more answer the
// Python path has no use for: whether the loops share no lattice point (see lattice_apart) and, when they do not,
// the outer loop each hole belongs to (see hole_owners).
#include "native.hpp"

#include <algorithm>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace medialedit {

namespace {

struct Lp {
    std::int64_t x, y;
    bool operator==(const Lp& o) const { return x == o.x && y == o.y; }
    bool operator<(const Lp& o) const { return x < o.x || (x == o.x && y < o.y); }
};

using Ring = std::vector<Lp>;
struct Box {
    std::int64_t x0, y0, x1, y1;
};

__int128 cross(const Lp& a, const Lp& b) { return (__int128)a.x * b.y - (__int128)a.y * b.x; }

// rings_kept with tolerance 0 for one ring: positions (into ring) of the vertices kept, in order. Repeated
// vertices go first (the last copy stays), then all straight vertices at once, pass after pass.
std::vector<std::int64_t> kept_positions(const Ring& ring) {
    std::vector<std::int64_t> idx(ring.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<std::int64_t>(i);
    std::vector<char> drop;
    while (idx.size() >= 3) {
        const std::size_t m = idx.size();
        drop.assign(m, 0);
        bool any = false;
        for (std::size_t i = 0; i < m; ++i) {
            if (ring[idx[i]] == ring[idx[(i + 1) % m]]) drop[i] = any = true;
        }
        if (!any) {
            for (std::size_t i = 0; i < m; ++i) {
                const Lp& p = ring[idx[(i + m - 1) % m]];
                const Lp& c = ring[idx[i]];
                const Lp& n = ring[idx[(i + 1) % m]];
                if (cross({c.x - p.x, c.y - p.y}, {n.x - c.x, n.y - c.y}) == 0) drop[i] = any = true;
            }
            if (!any) break;
        }
        std::size_t k = 0;
        for (std::size_t i = 0; i < m; ++i) {
            if (!drop[i]) idx[k++] = idx[i];
        }
        idx.resize(k);
    }
    return idx;
}

Box box_of(const Lp* pts, std::size_t n) {
    Box b{pts[0].x, pts[0].y, pts[0].x, pts[0].y};
    for (std::size_t i = 1; i < n; ++i) {
        b.x0 = std::min(b.x0, pts[i].x);
        b.y0 = std::min(b.y0, pts[i].y);
        b.x1 = std::max(b.x1, pts[i].x);
        b.y1 = std::max(b.y1, pts[i].y);
    }
    return b;
}

// Cleaned ring and, appended to boxes, the box of every stretch between consecutive kept vertices that does not
// run straight forwards (loops.py _spike_boxes; only for a ring left with three or more vertices).
Ring clean(const Ring& ring, std::vector<Box>& boxes) {
    const std::vector<std::int64_t> kept = kept_positions(ring);
    Ring out;
    out.reserve(kept.size());
    for (std::int64_t k : kept) out.push_back(ring[k]);
    const auto n = static_cast<std::int64_t>(ring.size());
    if (kept.size() < 3 || static_cast<std::int64_t>(kept.size()) == n) return out;
    Ring run;
    for (std::size_t t = 0; t < kept.size(); ++t) {
        const std::int64_t k0 = kept[t], k1 = kept[(t + 1) % kept.size()];
        const std::int64_t gap = ((k1 - k0 - 1) % n + n) % n;
        if (gap == 0) continue;
        run.clear();
        for (std::int64_t s = 0; s <= gap + 1; ++s) run.push_back(ring[(k0 + s) % n]);
        const Lp d{ring[k1].x - ring[k0].x, ring[k1].y - ring[k0].y};
        bool bad = false;
        __int128 last = 0;
        for (std::size_t s = 0; s < run.size() && !bad; ++s) {
            const Lp rel{run[s].x - ring[k0].x, run[s].y - ring[k0].y};
            const __int128 proj = (__int128)rel.x * d.x + (__int128)rel.y * d.y;
            bad = cross(d, rel) != 0 || (s > 0 && proj <= last);
            last = proj;
        }
        if (bad) boxes.push_back(box_of(run.data(), run.size()));
    }
    return out;
}

__int128 area2(const Ring& r) {
    __int128 s = 0;
    if (r.empty()) return s;
    const Lp o = r[0];
    for (std::size_t i = 0; i < r.size(); ++i) {
        const Lp& a = r[i];
        const Lp& b = r[(i + 1) % r.size()];
        s += cross({a.x - o.x, a.y - o.y}, {b.x - o.x, b.y - o.y});
    }
    return s;
}

bool repeats(const Ring& r) {
    Ring s = r;
    std::sort(s.begin(), s.end());
    return std::adjacent_find(s.begin(), s.end()) != s.end();
}

struct LpHash {
    std::size_t operator()(const Lp& p) const {
        return std::hash<std::int64_t>()(p.x * 0x9E3779B97F4A7C15LL ^ (p.y + 0x632BE59BD9B4E019LL));
    }
};

// loops.py split_loops: a ring that touches itself at vertices, as loops that do not.
std::vector<Ring> split_loops(const Ring& ring) {
    Ring stack;
    std::unordered_map<Lp, std::size_t, LpHash> where;
    std::vector<Ring> loops;
    for (const Lp& p : ring) {
        auto it = where.find(p);
        if (it != where.end()) {
            const std::size_t j = it->second;
            Ring loop(stack.begin() + static_cast<std::ptrdiff_t>(j), stack.end());
            for (std::size_t q = 1; q < loop.size(); ++q) where.erase(loop[q]);
            stack.resize(j + 1);
            loops.push_back(std::move(loop));
        } else {
            where.emplace(p, stack.size());
            stack.push_back(p);
        }
    }
    loops.push_back(std::move(stack));
    return loops;
}

struct Out {
    std::vector<std::int64_t> pts, offsets{0}, path, sign, boxes, box_path;
    void loop(const Ring& r, std::int64_t k, int s) {
        for (const Lp& p : r) {
            pts.push_back(p.x);
            pts.push_back(p.y);
        }
        offsets.push_back(static_cast<std::int64_t>(pts.size() / 2));
        path.push_back(k);
        sign.push_back(s);
    }
    void box(const Box& b, std::int64_t k) {
        boxes.insert(boxes.end(), {b.x0, b.y0, b.x1, b.y1});
        box_path.push_back(k);
    }
};

// loops.py _ring_pieces for a cleaned ring that touches itself.
void ring_pieces(const Ring& ring, std::int64_t k, std::vector<Box>& lost, Out& out) {
    const std::vector<Ring> pieces = split_loops(ring);
    std::vector<Ring> cleaned;
    for (const Ring& piece : pieces) cleaned.push_back(clean(piece, lost));
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        const __int128 a = cleaned[i].size() >= 3 ? area2(cleaned[i]) : 0;
        if (a != 0) {
            out.loop(cleaned[i], k, a > 0 ? 1 : -1);
        } else if (!pieces[i].empty()) {
            lost.push_back(box_of(pieces[i].data(), pieces[i].size()));
        }
    }
    Ring first = pieces[0], rest;
    for (std::size_t i = 1; i < pieces.size(); ++i) rest.insert(rest.end(), pieces[i].begin(), pieces[i].end());
    std::sort(first.begin(), first.end());
    first.erase(std::unique(first.begin(), first.end()), first.end());
    std::sort(rest.begin(), rest.end());
    Ring common;
    std::set_intersection(first.begin(), first.end(), rest.begin(), rest.end(), std::back_inserter(common));
    common.erase(std::unique(common.begin(), common.end()), common.end());
    for (const Lp& p : common) lost.push_back({p.x, p.y, p.x, p.y});
}

std::int64_t gcd64(std::int64_t a, std::int64_t b) {
    while (b) {
        const std::int64_t t = a % b;
        a = b;
        b = t;
    }
    return a;
}

// Whether no lattice point lies on two of the loops, or twice on one (every lattice point of every side counted,
// not only the vertices): one bit per lattice point of the loops' bounding box.
bool lattice_apart(const std::vector<std::int64_t>& pts, const std::vector<std::int64_t>& offsets) {
    if (pts.empty()) return true;
    std::int64_t x0 = pts[0], x1 = pts[0], y0 = pts[1], y1 = pts[1];
    for (std::size_t i = 0; i < pts.size(); i += 2) {
        x0 = std::min(x0, pts[i]);
        x1 = std::max(x1, pts[i]);
        y0 = std::min(y0, pts[i + 1]);
        y1 = std::max(y1, pts[i + 1]);
    }
    const std::int64_t w = x1 - x0 + 1;
    std::vector<std::uint64_t> bits(static_cast<std::size_t>((w * (y1 - y0 + 1) + 63) / 64), 0);
    for (std::size_t r = 0; r + 1 < offsets.size(); ++r) {
        const std::int64_t s = offsets[r], e = offsets[r + 1];
        for (std::int64_t i = s; i < e; ++i) {
            const std::int64_t j = i + 1 < e ? i + 1 : s;
            const std::int64_t x = pts[2 * i], y = pts[2 * i + 1];
            const std::int64_t dx = pts[2 * j] - x, dy = pts[2 * j + 1] - y;
            const std::int64_t g = gcd64(dx < 0 ? -dx : dx, dy < 0 ? -dy : dy);
            if (g == 0) return false;
            const std::int64_t sx = dx / g, sy = dy / g;
            std::int64_t k = (y - y0) * w + (x - x0);
            const std::int64_t step = sy * w + sx;
            for (std::int64_t t = 0; t < g; ++t, k += step) {
                std::uint64_t& word = bits[static_cast<std::size_t>(k >> 6)];
                const std::uint64_t bit = std::uint64_t(1) << (k & 63);
                if (word & bit) return false;
                word |= bit;
            }
        }
    }
    return true;
}

// Whether q lies strictly inside the ring pts[s:e] (exact: integer crossing number, on the ring = not inside).
bool strictly_inside(const std::vector<std::int64_t>& pts, std::int64_t s, std::int64_t e, const Lp& q) {
    bool inside = false;
    for (std::int64_t i = s; i < e; ++i) {
        const std::int64_t j = i + 1 < e ? i + 1 : s;
        const Lp a{pts[2 * i], pts[2 * i + 1]}, b{pts[2 * j], pts[2 * j + 1]};
        const __int128 c = cross({b.x - a.x, b.y - a.y}, {q.x - a.x, q.y - a.y});
        if (c == 0 && std::min(a.x, b.x) <= q.x && q.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= q.y &&
            q.y <= std::max(a.y, b.y)) {
            return false;  // on a side
        }
        if ((a.y > q.y) != (b.y > q.y)) {
            // the side crosses the horizontal line through q: to the right of q?
            if ((c > 0) == (b.y > a.y)) inside = !inside;
        }
    }
    return inside;
}

// For every hole loop (sign < 0), the smallest outer loop (sign > 0) that strictly holds the white point of its
// path, or -1; -1 for the outer loops.
std::vector<std::int64_t> hole_owners(const Out& out, const std::int64_t* white) {
    const std::size_t n = out.path.size();
    std::vector<std::int64_t> owner(n, -1);
    std::vector<std::size_t> shells;
    std::vector<Box> boxes(n);
    std::vector<__int128> area(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (out.sign[i] <= 0) continue;
        shells.push_back(i);
        const std::int64_t s = out.offsets[i], e = out.offsets[i + 1];
        Ring r;
        for (std::int64_t v = s; v < e; ++v) r.push_back({out.pts[2 * v], out.pts[2 * v + 1]});
        boxes[i] = box_of(r.data(), r.size());
        area[i] = area2(r);
    }
    for (std::size_t h = 0; h < n; ++h) {
        if (out.sign[h] >= 0) continue;
        const Lp q{white[2 * out.path[h]], white[2 * out.path[h] + 1]};
        for (std::size_t i : shells) {
            const Box& b = boxes[i];
            if (q.x <= b.x0 || q.x >= b.x1 || q.y <= b.y0 || q.y >= b.y1) continue;
            if (owner[h] >= 0 && area[i] >= area[owner[h]]) continue;
            if (strictly_inside(out.pts, out.offsets[i], out.offsets[i + 1], q)) owner[h] = static_cast<std::int64_t>(i);
        }
    }
    return owner;
}

IntArray as_array(const std::vector<std::int64_t>& v, py::ssize_t cols) {
    IntArray out({static_cast<py::ssize_t>(v.size()) / cols, cols});
    std::copy(v.begin(), v.end(), out.mutable_data());
    return out;
}

}  // namespace

void loops_of(const std::int64_t* pp, const std::int64_t* po, std::int64_t K, const std::int64_t* white, LoopSet& set) {
    Out out;
    bool apart = true, split = false;
    Ring ring;
    std::vector<Box> lost;
    for (std::int64_t k = 0; k < K; ++k) {
        ring.clear();
        lost.clear();
        for (std::int64_t i = po[k]; i < po[k + 1]; ++i) ring.push_back({pp[2 * i], pp[2 * i + 1]});
        const Ring c = clean(ring, lost);
        const __int128 a = c.size() >= 3 ? area2(c) : 0;
        const bool touches = c.size() >= 3 && repeats(c);
        if (c.size() >= 3 && a != 0 && !touches) {
            out.loop(c, k, a > 0 ? 1 : -1);
        } else if (touches) {
            ring_pieces(c, k, lost, out);
        } else if (!c.empty()) {
            lost.push_back(box_of(c.data(), c.size()));
        }
        for (const Box& b : lost) out.box(b, k);
    }
    for (std::size_t i = 1; i < out.path.size(); ++i) split = split || out.path[i] == out.path[i - 1];
    apart = lattice_apart(out.pts, out.offsets);
    set.owner.clear();
    if (apart && !split) set.owner = hole_owners(out, white);
    set.certified = apart && !split;
    set.pts = std::move(out.pts);
    set.offsets = std::move(out.offsets);
    set.path = std::move(out.path);
    set.sign = std::move(out.sign);
    set.boxes = std::move(out.boxes);
    set.box_path = std::move(out.box_path);
}

py::tuple loop_set_tuple(const LoopSet& set) {
    return py::make_tuple(as_array(set.pts, 2), as_array(set.offsets, 1).reshape({py::ssize_t(set.offsets.size())}),
                          as_array(set.path, 1).reshape({py::ssize_t(set.path.size())}),
                          as_array(set.sign, 1).reshape({py::ssize_t(set.sign.size())}), as_array(set.boxes, 4),
                          as_array(set.box_path, 1).reshape({py::ssize_t(set.box_path.size())}), set.certified,
                          as_array(set.owner, 1).reshape({py::ssize_t(set.owner.size())}));
}

py::tuple corridor_loops(const IntArray& points, const IntArray& offsets, const IntArray& white) {
    if (points.ndim() != 2 || points.shape(1) != 2 || offsets.ndim() != 1 || offsets.shape(0) < 1) {
        throw std::invalid_argument("corridor_loops: (P, 2) points and (K + 1,) offsets");
    }
    if (white.ndim() != 2 || white.shape(1) != 2 || white.shape(0) != offsets.shape(0) - 1) {
        throw std::invalid_argument("corridor_loops: (K, 2) white points, one per path");
    }
    const std::int64_t* po = offsets.data();
    const std::int64_t K = offsets.shape(0) - 1;
    for (std::int64_t k = 0; k < K; ++k) {
        if (po[k] < 0 || po[k] > po[k + 1] || po[k + 1] > points.shape(0)) {
            throw std::invalid_argument("corridor_loops: offsets out of order or out of bounds");
        }
    }
    LoopSet set;
    {
        py::gil_scoped_release release;
        loops_of(points.data(), po, K, white.data(), set);
    }
    return loop_set_tuple(set);
}

std::int64_t distinct_of(const std::int64_t* pf, const std::int64_t* ps, const std::int64_t* pe, std::int64_t k) {
    std::int64_t lo = 0, hi = -1;
    for (std::int64_t r = 0; r < k; ++r) {
        for (std::int64_t i = ps[r]; i < pe[r]; ++i) {
            if (hi < lo) {
                lo = hi = pf[i];
            } else {
                lo = std::min(lo, pf[i]);
                hi = std::max(hi, pf[i]);
            }
        }
    }
    if (hi < lo) return 0;
    std::vector<std::uint64_t> bits(static_cast<std::size_t>((hi - lo) / 64 + 1), 0);
    std::int64_t count = 0;
    for (std::int64_t r = 0; r < k; ++r) {
        for (std::int64_t i = ps[r]; i < pe[r]; ++i) {
            const std::uint64_t off = static_cast<std::uint64_t>(pf[i] - lo);
            std::uint64_t& word = bits[off >> 6];
            const std::uint64_t bit = std::uint64_t(1) << (off & 63);
            count += (word & bit) ? 0 : 1;
            word |= bit;
        }
    }
    return count;
}

std::int64_t distinct(const IntArray& flat, const IntArray& starts, const IntArray& ends) {
    if (flat.ndim() != 1 || starts.ndim() != 1 || ends.ndim() != 1 || starts.shape(0) != ends.shape(0)) {
        throw std::invalid_argument("distinct: flat values and ranges starts[i]:ends[i]");
    }
    const std::int64_t* ps = starts.data();
    const std::int64_t* pe = ends.data();
    const std::int64_t n = flat.shape(0), k = starts.shape(0);
    for (std::int64_t r = 0; r < k; ++r) {
        if (ps[r] < 0 || ps[r] > pe[r] || pe[r] > n) throw std::invalid_argument("distinct: a range is out of bounds");
    }
    return distinct_of(flat.data(), ps, pe, k);
}

}  // namespace medialedit
