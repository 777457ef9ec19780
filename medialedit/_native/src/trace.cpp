// The boundary of a mask in one native call (medialedit/core/raster/boundary.py, trace_boundary): the corridors,
// their shortest closed paths and loops, and, in the common case, the figure itself as WKB, so that a clean
// silhouette costs one crossing into C++ and one GEOS parse. Whatever needs more (filling holes, counting pixels
// lost along a path, loops that are not certified) is handed back as arrays for the Python steps.
#include "native.hpp"

#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace medialedit {

namespace {

// Little-endian WKB writer (ISO/OGC simple features: byte order 1, a uint32 type, uint32 counts, float64 x, y).
struct Wkb {
    std::string out;
    void u8(std::uint8_t v) { out.push_back(static_cast<char>(v)); }
    // the bytes of an unsigned integer, least significant first, whatever the host's byte order
    template <class U>
    void little(U v) {
        char bytes[sizeof(U)];
        for (std::size_t k = 0; k < sizeof(U); ++k) bytes[k] = static_cast<char>((v >> (8 * k)) & 0xFF);
        out.append(bytes, sizeof(U));
    }
    void u32(std::uint32_t v) { little(v); }
    void f64(double v) {
        std::uint64_t bits;
        std::memcpy(&bits, &v, 8);
        little(bits);
    }
    void header(std::uint32_t type) {
        u8(1);
        u32(type);
    }
};

}  // namespace

std::string wkb_of(const std::int64_t* pp, const std::int64_t* po, const std::int64_t* ps, const std::int64_t* pw,
                   std::int64_t n) {
    std::int64_t outers = 0, total = 0;
    for (std::int64_t i = 0; i < n; ++i) {
        outers += ps[i] > 0;
        total += po[i + 1] - po[i] + 1;
    }
    // the holes of every outer loop, in loop order
    std::vector<std::vector<std::int64_t>> holes(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) {
        if (ps[i] < 0) holes[static_cast<std::size_t>(pw[i])].push_back(i);
    }
    Wkb w;
    w.out.reserve(static_cast<std::size_t>(16 * total + 13 * n + 9 * outers + 9));
    auto ring = [&](std::int64_t i) {
        w.u32(static_cast<std::uint32_t>(po[i + 1] - po[i] + 1));  // closed: the first point again at the end
        for (std::int64_t v = po[i]; v < po[i + 1]; ++v) {
            w.f64(static_cast<double>(pp[2 * v]));
            w.f64(static_cast<double>(pp[2 * v + 1]));
        }
        w.f64(static_cast<double>(pp[2 * po[i]]));
        w.f64(static_cast<double>(pp[2 * po[i] + 1]));
    };
    if (outers > 1) {
        w.header(6);
        w.u32(static_cast<std::uint32_t>(outers));
    }
    for (std::int64_t i = 0; i < n; ++i) {
        if (ps[i] <= 0) continue;
        const auto& own = holes[static_cast<std::size_t>(i)];
        w.header(3);
        w.u32(static_cast<std::uint32_t>(1 + own.size()));
        ring(i);
        for (const std::int64_t hl : own) ring(hl);
    }
    return std::move(w.out);
}

py::bytes polygon_wkb(const IntArray& points, const IntArray& offsets, const IntArray& sign, const IntArray& owner) {
    const std::int64_t n = sign.shape(0);
    if (points.ndim() != 2 || points.shape(1) != 2 || offsets.ndim() != 1 || offsets.shape(0) != n + 1 ||
        owner.shape(0) != n) {
        throw std::invalid_argument("polygon_wkb: (P, 2) points, (N + 1,) offsets, (N,) sign and owner");
    }
    const std::int64_t* po = offsets.data();
    const std::int64_t* ps = sign.data();
    const std::int64_t* pw = owner.data();
    std::int64_t outers = 0;
    for (std::int64_t i = 0; i < n; ++i) {
        if (po[i] < 0 || po[i] + 3 > po[i + 1] || po[i + 1] > points.shape(0)) {
            throw std::invalid_argument("polygon_wkb: offsets out of order, out of bounds, or a loop of < 3 points");
        }
        if (ps[i] < 0 && (pw[i] < 0 || pw[i] >= n || ps[pw[i]] <= 0)) {
            throw std::invalid_argument("polygon_wkb: a hole's owner is not an outer loop");
        }
        outers += ps[i] > 0;
    }
    if (outers == 0) throw std::invalid_argument("polygon_wkb: no outer loop");
    return py::bytes(wkb_of(points.data(), po, ps, pw, n));
}

namespace {

IntArray column(const std::vector<std::int64_t>& v, py::ssize_t cols) {
    IntArray out({static_cast<py::ssize_t>(v.size()) / cols, cols});
    std::copy(v.begin(), v.end(), out.mutable_data());
    return out;
}

// The traced figure when nothing but the loops themselves is needed: certified loops, every hole owned, some
// outer loop, and no box of lost pixels on a path that kept a loop (those need exact counts against the figure).
struct Quick {
    bool ok = false;
    std::string wkb;
    std::int64_t dropped = 0, filled = 0, outers = 0, holes = 0;
};

Quick quick_figure(const LoopSet& set, const std::vector<std::int64_t>& bs, const std::vector<std::int64_t>& ws,
                   const std::vector<std::int64_t>& table) {
    Quick q;
    if (!set.certified) return q;
    const std::size_t K = table.size() / 4, n = set.sign.size();
    std::vector<char> has_loop(K, 0);
    for (const std::int64_t k : set.path) has_loop[static_cast<std::size_t>(k)] = 1;
    for (std::size_t i = 0; i < n; ++i) {
        if (set.sign[i] < 0 && set.owner[i] < 0) return q;
        (set.sign[i] > 0 ? q.outers : q.holes) += 1;
    }
    for (const std::int64_t k : set.box_path) {
        if (has_loop[static_cast<std::size_t>(k)]) return q;
    }
    if (q.outers == 0) return q;
    // pixels of the corridors that gave no loop: all black ones dropped (outer), all white ones filled (holes)
    std::vector<std::int64_t> lo[2], hi[2];
    for (std::size_t k = 0; k < K; ++k) {
        if (has_loop[k]) continue;
        const int outer = table[4 * k + 2] != 0;
        lo[outer].push_back(table[4 * k]);
        hi[outer].push_back(table[4 * k + 1]);
    }
    q.dropped = distinct_of(bs.data(), lo[1].data(), hi[1].data(), static_cast<std::int64_t>(lo[1].size()));
    q.filled = distinct_of(ws.data(), lo[0].data(), hi[0].data(), static_cast<std::int64_t>(lo[0].size()));
    q.wkb = wkb_of(set.pts.data(), set.offsets.data(), set.sign.data(), set.owner.data(), static_cast<std::int64_t>(n));
    q.ok = true;
    return q;
}

}  // namespace

py::tuple trace_mask(const ByteArray& mask, std::int64_t max_holes) {
    if (mask.ndim() != 2) throw std::invalid_argument("trace_mask: a 2-D 0/1 mask");
    const std::int64_t h = mask.shape(0), w = mask.shape(1), wp = w + 2;
    std::vector<std::int64_t> bs, ws, table;
    LoopSet set;
    Quick quick;
    bool traced = false;
    {
        py::gil_scoped_release release;
        scan_mask(mask.data(), h, w, bs, ws, table);
        const std::int64_t K = static_cast<std::int64_t>(table.size() / 4);
        std::int64_t hole_corridors = 0;
        for (std::int64_t k = 0; k < K; ++k) hole_corridors += table[4 * k + 2] == 0;
        if (hole_corridors <= max_holes) {
            traced = true;
            std::vector<std::int64_t> points, offsets, white(2 * K);
            shortest_paths(bs.data(), ws.data(), static_cast<std::int64_t>(bs.size()), wp, table.data(), K, points,
                           offsets);
            for (std::int64_t k = 0; k < K; ++k) {  // the white end of each corridor's first portal, (x, y)
                const std::int64_t f = ws[static_cast<std::size_t>(table[4 * k])];
                white[2 * k] = f % wp - 1;
                white[2 * k + 1] = f / wp - 1;
            }
            loops_of(points.data(), offsets.data(), K, white.data(), set);
            quick = quick_figure(set, bs, ws, table);
        }
    }
    if (quick.ok) {  // nothing else is needed: no arrays made
        const py::object none = py::none();
        return py::make_tuple(none, none, none, none,
                              py::make_tuple(py::bytes(quick.wkb), quick.dropped, quick.filled, quick.outers, quick.holes));
    }
    return py::make_tuple(column(bs, 1).reshape({static_cast<py::ssize_t>(bs.size())}),
                          column(ws, 1).reshape({static_cast<py::ssize_t>(ws.size())}), column(table, 4),
                          traced ? py::object(loop_set_tuple(set)) : py::object(py::none()), py::none());
}

}  // namespace medialedit
