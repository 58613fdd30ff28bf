// Tile-binned, fixed-point, half-space rasterizer (Pineda 1988) that writes what an OpenGL frame
// buffer would hold: float window depth and eye-space normals. This file runs a frame: its stages
// are the vertex stage and triangle set-up (setup.cpp), binning (binning.h) and the tile kernel
// (band_kernel.inl, once per instruction set, chosen by RasterParams::path; all give the same
// bits).
//
// Pipeline: a vertex stage (transform, outcodes and window positions once per vertex), triangle
// set-up and binning in fixed chunks of triangles (each chunk bins its own triangles to tiles, in
// submission order), then one task per tile that clears it, scan-converts its triangles chunk by
// chunk into depth and a visibility buffer, and resolves the visible triangles' normals while the
// tile is still in cache.
//
// Determinism: every value a pixel receives is a function of one triangle's set-up and the pixel's
// absolute coordinates, evaluated in exact integer or fixed-order IEEE arithmetic. Each tile visits
// its triangles in submission order and is written by one task, so neither thread count nor
// scheduling nor instruction set can change a bit.
#include "ssao/raster/rasterizer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <time.h>

#include "binning.h"
#include "ssao/core/error.h"
#include "ssao/core/parallel.h"
#include "tile_kernels.h"

namespace ssao {

using namespace raster_detail;

namespace {

double now_ms() {
    using namespace std::chrono;
    return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

int64_t thread_cpu_ns() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return int64_t(t.tv_sec) * 1000000000 + t.tv_nsec;
}

struct FramePool {
    std::mutex lock;
    std::vector<std::unique_ptr<RasterFrame>> free;
};

FramePool& frame_pool() {
    static auto* pool = new FramePool(); // never destroyed: may be used until exit
    return *pool;
}

// A frame's scratch memory from the pool (concurrent calls each get their own), returned on
// destruction. At most kPooledFrames are kept.
constexpr size_t kPooledFrames = 4;
struct FrameLease {
    std::unique_ptr<RasterFrame> f;
    FrameLease() {
        FramePool& p = frame_pool();
        std::lock_guard<std::mutex> guard(p.lock);
        if (!p.free.empty()) {
            f = std::move(p.free.back());
            p.free.pop_back();
        }
        if (!f) f = std::make_unique<RasterFrame>();
    }
    ~FrameLease() {
        FramePool& p = frame_pool();
        std::lock_guard<std::mutex> guard(p.lock);
        if (p.free.size() < kPooledFrames) p.free.push_back(std::move(f));
    }
    FrameLease(const FrameLease&) = delete;
    FrameLease& operator=(const FrameLease&) = delete;
    RasterFrame& operator*() { return *f; }
};

// Checks the parameters (throws before anything is written) and sizes the frame's arrays.
void prepare_frame(const Mesh& mesh, const glm::mat4& view, const glm::mat4& projection,
                   const RasterParams& params, RasterStats& st, RasterFrame& f, FrameInputs& in) {
    check_inputs(mesh, params);
    const int W = params.width, H = params.height;
    if (size_t(W) * size_t(H) > (size_t(1) << 28)) {
        // A bad index is reported first (the set-up pass checks them where the size is valid).
        for (size_t i = 0; i < mesh.indices.size(); ++i)
            if (mesh.indices[i] >= mesh.positions.size()) throw_bad_index(mesh, i);
        throw Error("rasterize: viewport " + std::to_string(W) + "x" + std::to_string(H) +
                    " exceeds 2^28 pixels");
    }
    const size_t ntri = mesh.triangle_count();
    if (ntri >= size_t(kNoRecord)) throw Error("rasterize: more than 2^32 - 2 triangles");
    st.triangles_in = ntri;

    Setup& s = f.s;
    s.width = W;
    s.height = H;
    s.half_w = 0.5 * W;
    s.half_h = 0.5 * H;
    s.guard_x = 1.0 + 2.0 * kGuardPixels / W;
    s.guard_y = 1.0 + 2.0 * kGuardPixels / H;
    s.cull_backfaces = params.cull_backfaces;
    s.tiles_x = (W + kTileColumns - 1) / kTileColumns;
    s.ntiles = s.tiles_x * ((H + kTileRows - 1) / kTileRows);

    in.mesh = &mesh;
    in.nv = mesh.positions.size();
    in.ntri = ntri;
    in.flat = mesh.normals.empty();
    in.normal_matrix = glm::mat3(view); // lookAt is a rotation + translation
    in.view_d = glm::dmat4(view);
    in.projection_d = glm::dmat4(projection);
    in.vertex_chunks = int((in.nv + kVertexChunk - 1) / kVertexChunk);
    in.triangle_chunks = int((ntri + kTriangleChunk - 1) / kTriangleChunk);
    VertexData& vd = f.vd;
    vd.clip.resize(in.nv);
    vd.out.resize(in.nv);
    vd.eye_pos.resize(in.flat ? in.nv : 0);
    vd.eye_nrm.resize(in.flat ? 0 : in.nv);
    // A triangle that needs no clipping fills the slot of its input index, so chunks need no
    // concatenation.
    f.ntri = uint32_t(ntri);
    f.tris = f.tri_slots.reserve(std::max<size_t>(ntri, 1));
    f.normals = f.normal_slots.reserve(std::max<size_t>(ntri, 1));
    f.nchunks = in.triangle_chunks;
    if (f.chunks.size() < size_t(f.nchunks)) f.chunks.resize(size_t(f.nchunks));
}

// A spin-wait hint to the core: PAUSE on x86-64, YIELD on aarch64.
inline void spin_pause() {
#if defined(__x86_64__)
    __builtin_ia32_pause();
#elif defined(__aarch64__)
    __asm__ __volatile__("yield");
#endif
}

BandJob band_job(const RasterFrame& f, int tile) {
    BandJob j;
    j.width = f.s.width;
    j.height = f.s.height;
    j.tile = tile;
    j.tx0 = (tile % f.s.tiles_x) * kTileColumns;
    j.ty0 = (tile / f.s.tiles_x) * kTileRows;
    j.tx1 = std::min(f.s.width, j.tx0 + kTileColumns) - 1;
    j.ty1 = std::min(f.s.height, j.ty0 + kTileRows) - 1;
    j.chunks = f.bins.data();
    j.nchunks = int(f.bins.size());
    j.tris = f.tris;
    j.ntri = f.ntri;
    j.normals = f.normals;
    j.overflow_normals = f.overflow_normals.data();
    j.stride = 0;
    j.phase_ns = nullptr;
    j.depth = nullptr;
    j.prim = nullptr;
    j.nx = j.ny = j.nz = nullptr;
    return j;
}

} // namespace

namespace raster_detail {
int64_t profile_clock_ns() {
    using namespace std::chrono;
    return duration_cast<nanoseconds>(steady_clock::now().time_since_epoch()).count();
}
} // namespace raster_detail

SimdPath resolve_raster_path(SimdPath requested) {
    const SimdPath path = resolve_simd_path(requested); // throws when this CPU lacks it
    return path == SimdPath::scalar ? baseline_tile_path() : path;
}

GBuffer rasterize(const Mesh& mesh, const glm::mat4& view, const glm::mat4& projection,
                  const RasterParams& params, RasterStats* stats) {
    GBuffer g;
    rasterize(mesh, view, projection, params, g, stats);
    return g;
}

void rasterize(const Mesh& mesh, const glm::mat4& view, const glm::mat4& projection,
               const RasterParams& params, GBuffer& g, RasterStats* stats) {
    RasterStats st;
    st.path = resolve_raster_path(params.path); // before anything is written
    const BandKernel kernel = tile_kernel(st.path);
    const bool timed = params.profile != nullptr;
    const int64_t start_ns = timed ? profile_clock_ns() : 0;
    const double t0 = now_ms();
    FrameLease lease;
    RasterFrame& f = *lease;
    FrameInputs in;
    prepare_frame(mesh, view, projection, params, st, f, in);
    const int W = params.width, H = params.height, threads = std::max(1, params.threads);

    // One parallel region per frame: a list of tasks (vertex chunks, triangle chunks, one merge,
    // tiles) claimed stage by stage from one counter, each waiting only for what it reads. A thread
    // that joins late (waking a pool thread can take milliseconds on a loaded machine) simply
    // claims later tasks; no thread waits for one that has not started, since every task of an
    // earlier stage was claimed by a running thread. Within a stage a claim takes its task from a
    // TaskList (core/parallel.h), so each core keeps to the same bands and chunks from frame to
    // frame. Outputs depend only on the task, never on who ran it.
    const int nv = in.vertex_chunks, nt = in.triangle_chunks, ntiles = f.s.ntiles;
    const int merge_task = nv + nt, total = merge_task + 1 + ntiles;
    std::atomic<int> next{0}, vertices_done{0}, triangles_done{0}, merged{0};
    TaskList vertex_list(nv, threads > 1), setup_list(nt, threads > 1),
        tile_list(ntiles, threads > 1);
    std::atomic<bool> failed{false};
    std::exception_ptr error;
    std::mutex error_lock;
    double t1 = t0;
    // Profiling: each thread sums its own task times and stage ends, added up when it leaves.
    struct Times {
        int64_t vertex = 0, setup = 0, sort = 0, merge = 0, tile[3] = {0, 0, 0}, wait = 0;
        int64_t vertex_end = 0, setup_end = 0, merge_end = 0;
        int64_t thread_wall = 0, thread_cpu = 0;
    };
    Times sum;
    std::mutex sum_lock;
    auto wait_for = [&](const std::atomic<int>& count, int target, Times& mine) {
        if (count.load(std::memory_order_acquire) >= target) return true;
        const int64_t w0 = timed ? profile_clock_ns() : 0;
        for (int spin = 0; count.load(std::memory_order_acquire) < target; ++spin) {
            if (failed.load(std::memory_order_relaxed)) return false;
            if (spin < 2048)
                spin_pause();
            else
                std::this_thread::yield();
        }
        if (timed) mine.wait += profile_clock_ns() - w0;
        return true;
    };
    auto worker = [&] {
        Times mine;
        const int64_t wall0 = timed ? profile_clock_ns() : 0, cpu0 = timed ? thread_cpu_ns() : 0;
        for (;;) {
            const int k = next.fetch_add(1, std::memory_order_relaxed);
            if (k >= total || failed.load(std::memory_order_relaxed)) break;
            try {
                if (k < nv) {
                    const int64_t a = timed ? profile_clock_ns() : 0;
                    vertex_chunk(in, f, vertex_list.take());
                    if (timed) {
                        const int64_t b = profile_clock_ns();
                        mine.vertex += b - a;
                        mine.vertex_end = std::max(mine.vertex_end, b);
                    }
                    vertices_done.fetch_add(1, std::memory_order_release);
                } else if (k < merge_task) {
                    if (!wait_for(vertices_done, nv, mine)) break;
                    const int64_t a = timed ? profile_clock_ns() : 0;
                    setup_chunk(in, f, setup_list.take(), timed ? &mine.sort : nullptr);
                    if (timed) {
                        const int64_t b = profile_clock_ns();
                        mine.setup += b - a;
                        mine.setup_end = std::max(mine.setup_end, b);
                    }
                    triangles_done.fetch_add(1, std::memory_order_release);
                } else if (k == merge_task) {
                    if (!wait_for(triangles_done, nt, mine)) break;
                    const int64_t a = timed ? profile_clock_ns() : 0;
                    merge_chunks(in, f, st);
                    for (FloatPlane* p : {&g.depth, &g.nx, &g.ny, &g.nz}) p->resize(W, H);
                    g.prim_id.resize(W, H);
                    if (timed) {
                        mine.merge_end = profile_clock_ns();
                        mine.merge += mine.merge_end - a;
                    }
                    t1 = now_ms();
                    merged.store(1, std::memory_order_release);
                } else {
                    if (!wait_for(merged, 1, mine)) break;
                    BandJob j = band_job(f, tile_list.take());
                    j.stride = g.depth.stride();
                    j.depth = g.depth.data();
                    j.prim = g.prim_id.data();
                    j.nx = g.nx.data();
                    j.ny = g.ny.data();
                    j.nz = g.nz.data();
                    j.phase_ns = timed ? mine.tile : nullptr;
                    kernel(j);
                }
            } catch (...) {
                std::lock_guard<std::mutex> guard(error_lock);
                if (!error) error = std::current_exception();
                failed.store(true);
                break;
            }
        }
        if (!timed) return;
        mine.thread_cpu = thread_cpu_ns() - cpu0;
        mine.thread_wall = profile_clock_ns() - wall0;
        std::lock_guard<std::mutex> guard(sum_lock);
        sum.thread_wall += mine.thread_wall;
        sum.thread_cpu += mine.thread_cpu;
        sum.vertex += mine.vertex;
        sum.setup += mine.setup;
        sum.sort += mine.sort;
        sum.merge += mine.merge;
        for (int i = 0; i < 3; ++i) sum.tile[i] += mine.tile[i];
        sum.wait += mine.wait;
        sum.vertex_end = std::max(sum.vertex_end, mine.vertex_end);
        sum.setup_end = std::max(sum.setup_end, mine.setup_end);
        sum.merge_end = std::max(sum.merge_end, mine.merge_end);
    };
    const int64_t parallel_ns = timed ? profile_clock_ns() : 0;
    if (threads == 1)
        worker();
    else
        parallel_chunks(threads, threads, 1, [&](int, int) { worker(); });
    if (error) std::rethrow_exception(error);
    st.setup_ms = t1 - t0;
    st.raster_ms = now_ms() - t1; // scan conversion and the resolve, fused per tile
    if (timed) {
        const int64_t end_ns = profile_clock_ns();
        // A stage without tasks (no vertices) ends where the previous one did.
        const int64_t vertex_end = std::max(parallel_ns, sum.vertex_end);
        const int64_t setup_end = std::max(vertex_end, sum.setup_end);
        auto ms = [](int64_t ns) { return double(ns) * 1e-6; };
        RasterProfile& p = *params.profile;
        p = RasterProfile{};
        p.prepare_wall_ms = ms(parallel_ns - start_ns);
        p.vertex_wall_ms = ms(vertex_end - parallel_ns);
        p.setup_wall_ms = ms(setup_end - vertex_end);
        p.merge_wall_ms = ms(sum.merge_end - setup_end);
        p.tiles_wall_ms = ms(end_ns - sum.merge_end);
        p.vertex_ms = ms(sum.vertex);
        p.setup_ms = ms(sum.setup - sum.sort);
        p.bin_sort_ms = ms(sum.sort);
        p.merge_ms = ms(sum.merge);
        p.clear_ms = ms(sum.tile[0]);
        p.scan_ms = ms(sum.tile[1]);
        p.resolve_ms = ms(sum.tile[2]);
        p.wait_ms = ms(sum.wait);
        p.threads_wall_ms = ms(sum.thread_wall);
        p.threads_cpu_ms = ms(sum.thread_cpu);
        for (int c = 0; c < f.nchunks; ++c) p.bin_entries += f.chunks[size_t(c)].entries.size();
        const VertexData& vd = f.vd;
        p.scratch_bytes = vd.clip.size() * sizeof(vd.clip[0]) + vd.out.size() * sizeof(vd.out[0]) +
                          (vd.eye_pos.size() + vd.eye_nrm.size()) * sizeof(glm::vec3) +
                          st.triangles_rasterized * (sizeof(ScanTri) + sizeof(NormalPlane)) +
                          p.bin_entries * (sizeof(uint64_t) + sizeof(uint32_t));
    }
    if (stats) *stats = st;
}

Plane<uint32_t> count_coverage(const Mesh& mesh, const glm::mat4& view, const glm::mat4& projection,
                               const RasterParams& params, RasterStats* stats) {
    RasterStats st;
    resolve_raster_path(params.path); // the same parameter checks as rasterize
    st.path = baseline_tile_path();
    FrameLease lease;
    RasterFrame& f = *lease;
    FrameInputs in;
    prepare_frame(mesh, view, projection, params, st, f, in);
    const int threads = std::max(1, params.threads);
    parallel_chunks(threads, in.vertex_chunks, 1, [&](int b, int e) {
        for (int c = b; c < e; ++c) vertex_chunk(in, f, c);
    });
    parallel_chunks(threads, in.triangle_chunks, 1, [&](int b, int e) {
        for (int c = b; c < e; ++c) setup_chunk(in, f, c);
    });
    merge_chunks(in, f, st);
    Plane<uint32_t> count(params.width, params.height, 0u);
    parallel_chunks(threads, f.s.ntiles, 1, [&](int begin, int end) {
        for (int tile = begin; tile < end; ++tile)
            count_band_baseline(band_job(f, tile), count.data(), count.stride());
    });
    if (stats) *stats = st;
    return count;
}

} // namespace ssao
