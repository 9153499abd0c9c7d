// Force GLM inline in the ray loop (vector operators otherwise stay out of line at -O3).
#define GLM_FORCE_INLINE
#include "volume/raycaster.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include <time.h>
#include <vector>

#include "volume/base/format.h"
#include "volume/base/parallel_for.h"
#include "volume/depth_cues.h"
#include "volume/ray_march.h"
#include "volume/ray_packet.h"

namespace dc::volume {
namespace {

constexpr int kTile = 16;

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// Where the ray o + t·d (voxel space) is inside the cell box [−½, n − ½]³, as [t0, t1].
bool clipToBox(const glm::dvec3& o, const glm::dvec3& d, const Dims& dims, double& t0, double& t1) {
  for (int a = 0; a < 3; ++a) {
    const double lo = -0.5, hi = static_cast<double>(dims[a]) - 0.5;
    if (d[a] == 0.0) {
      if (o[a] < lo || o[a] > hi) return false;
      continue;
    }
    double ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t1 > t0;
}

// Camera, transforms and per-image constants shared by all tiles.
struct Frame {
  glm::dmat4 worldFromClip;
  glm::dmat4 voxelFromWorld;
  glm::dmat4 cameraFromWorld;
  glm::dvec4 background;
  int width, height;
  // Pixels [x0, x1) × [y0, y1) hold every ray that can meet the volume's box; the others
  // show the background without a ray being set up.
  glm::ivec4 footprint;
};

struct TileWork {
  const Frame& frame;
  const Volume& volume;
  const detail::MarchSetup& setup;
  Image& image;
  detail::PacketMarch packet;  // null: the scalar march
};

// Renders tiles [tileBegin, tileEnd) on worker `thread`; counts into locals (the workers'
// totals share cache lines otherwise) and adds them once at the end.
template <class T, CompositeMode kMode, bool kHooked>
void renderTiles(const TileWork& w, int tileBegin, int tileEnd, int thread,
                 detail::MarchCounters& totals, std::int64_t& rayTotal) {
  detail::MarchCounters counters;
  std::int64_t rays = 0, packetRays = 0;
  const VoxelSampler<T> sampler(w.volume);
  const detail::RayMarch<T, kMode, kHooked> march(w.setup, sampler);
  const Frame& f = w.frame;
  const int tilesX = (f.width + kTile - 1) / kTile;
  const glm::dvec4 bg = f.background;
  // A tile row's rays, marched one by one or in packets (kHooked: always one by one).
  detail::RayInput inputs[kTile];
  glm::vec4 accs[kTile];
  int hitX[kTile];
  for (int tile = tileBegin; tile < tileEnd; ++tile) {
    const int x0 = (tile % tilesX) * kTile, y0 = (tile / tilesX) * kTile;
    const int x1 = std::min(x0 + kTile, f.width);
    for (int py = y0; py < std::min(y0 + kTile, f.height); ++py) {
      int hits = 0;
      for (int px = x0; px < x1; ++px) {
        if (px < f.footprint.x || px >= f.footprint.z || py < f.footprint.y ||
            py >= f.footprint.w) {
          accs[px - x0] = glm::vec4(0.0f);
          if constexpr (kHooked) {
            if (w.setup.hooks->beginRay) w.setup.hooks->beginRay(px, py, thread);
            if (w.setup.hooks->endRay) w.setup.hooks->endRay(px, py, thread, accs[px - x0]);
          }
          continue;
        }
        // Camera::rayThroughPixel at the pixel centre, without a matrix inverse per pixel.
        const double ndcX = 2.0 * (px + 0.5) / f.width - 1.0;
        const double ndcY = 1.0 - 2.0 * (py + 0.5) / f.height;
        const glm::dvec4 nh = f.worldFromClip * glm::dvec4(ndcX, ndcY, -1.0, 1.0);
        const glm::dvec4 fh = f.worldFromClip * glm::dvec4(ndcX, ndcY, 1.0, 1.0);
        const glm::dvec3 nearW = glm::dvec3(nh) / nh.w, farW = glm::dvec3(fh) / fh.w;
        const double reach = glm::length(farW - nearW);
        const glm::dvec3 dir = (farW - nearW) / reach;
        const glm::dvec3 ov(f.voxelFromWorld * glm::dvec4(nearW, 1.0));
        const glm::dvec3 dv(f.voxelFromWorld * glm::dvec4(dir, 0.0));
        double t0 = 0.0, t1 = reach;
        glm::vec4& acc = accs[px - x0];
        acc = glm::vec4(0.0f);
        if constexpr (kHooked) {
          if (w.setup.hooks->beginRay) w.setup.hooks->beginRay(px, py, thread);
        }
        if (clipToBox(ov, dv, w.volume.dims(), t0, t1)) {
          const double d0 = -(f.cameraFromWorld * glm::dvec4(nearW, 1.0)).z;
          const double ds = -(f.cameraFromWorld * glm::dvec4(dir, 0.0)).z;
          const detail::RayInput in{.originVoxel = glm::vec3(ov),
                                    .dirVoxel = glm::vec3(dv),
                                    .originWorld = glm::vec3(nearW),
                                    .dirWorld = glm::vec3(dir),
                                    .tEnter = static_cast<float>(t0),
                                    .tExit = static_cast<float>(t1),
                                    .depth0 = static_cast<float>(d0),
                                    .depthSlope = static_cast<float>(ds),
                                    .px = px,
                                    .py = py,
                                    .thread = thread};
          ++rays;
          if (!kHooked && w.packet) {
            inputs[hits] = in;
            hitX[hits++] = px - x0;
          } else {
            acc = march.run(in, counters);
          }
        }
        if constexpr (kHooked) {
          if (w.setup.hooks->endRay) w.setup.hooks->endRay(px, py, thread, acc);
        }
      }
      packetRays += hits;
      for (int i = 0; i < hits; i += detail::kPacketLanes) {
        const int n = std::min(detail::kPacketLanes, hits - i);
        glm::vec4 out[detail::kPacketLanes];
        w.packet(w.setup, w.volume, inputs + i, n, out, counters);
        for (int l = 0; l < n; ++l) accs[hitX[i + l]] = out[l];
      }
      for (int px = x0; px < x1; ++px) {
        const glm::vec4& acc = accs[px - x0];
        // Over the background (RenderSettings: straight RGBA out).
        const double a = acc.a + (1.0 - acc.a) * bg.a;
        const glm::dvec3 p = glm::dvec3(acc) + (1.0 - acc.a) * bg.a * glm::dvec3(bg);
        const glm::dvec3 rgb = a > 0.0 ? p / a : glm::dvec3(0.0);
        float* out = &w.image.at(px, py, 0);
        out[0] = static_cast<float>(rgb.r);
        out[1] = static_cast<float>(rgb.g);
        out[2] = static_cast<float>(rgb.b);
        out[3] = static_cast<float>(a);
      }
    }
  }
  totals.samples += counters.samples;
  totals.skippedCells += counters.skippedCells;
  totals.packetRays += packetRays;
  rayTotal += rays;
}

using TileFn = void (*)(const TileWork&, int, int, int, detail::MarchCounters&, std::int64_t&);

template <class T, bool kHooked>
TileFn pickMode(CompositeMode m) {
  switch (m) {
    case CompositeMode::kDvr:
      return renderTiles<T, CompositeMode::kDvr, kHooked>;
    case CompositeMode::kMip:
      return renderTiles<T, CompositeMode::kMip, kHooked>;
    case CompositeMode::kMinip:
      return renderTiles<T, CompositeMode::kMinip, kHooked>;
    case CompositeMode::kAdditive:
      break;
  }
  return renderTiles<T, CompositeMode::kAdditive, kHooked>;
}

template <bool kHooked>
TileFn pickType(ScalarType t, CompositeMode m) {
  switch (t) {
    case ScalarType::kU8:
      return pickMode<std::uint8_t, kHooked>(m);
    case ScalarType::kI16:
      return pickMode<std::int16_t, kHooked>(m);
    case ScalarType::kU16:
      return pickMode<std::uint16_t, kHooked>(m);
    case ScalarType::kF32:
      break;
  }
  return pickMode<float, kHooked>(m);
}

// The range of cells (lo or hi end) whose samples have the whole gradient stencil
// (voxels i − 1 … i + 2 around floor(p)) inside the grid, allowing for rounding at the cell
// boundary; an empty range where the volume is too thin.
glm::ivec3 interiorCells(const MinMaxGrid& grid, const Dims& dims, bool hiEnd) {
  glm::ivec3 out;
  for (int a = 0; a < 3; ++a) {
    int hi = grid.cells()[a] - 2;
    while (hi >= 1 && std::int64_t{MinMaxGrid::kCell} * (hi + 1) + 2 > dims[a] - 1) --hi;
    out[a] = hiEnd ? hi : 1;
  }
  return out;
}

// The pixels whose centre rays can meet the volume's box: the bounding rectangle of its
// projected corners, one pixel wider each way for rounding; the whole image where a corner
// lies behind the eye (the projection then no longer bounds the box).
glm::ivec4 boxFootprint(const Camera& camera, const Volume& volume) {
  const glm::ivec4 whole(0, 0, camera.width, camera.height);
  const glm::dmat4 clipFromVoxel = camera.clipFromWorld() * volume.worldFromVoxel();
  const Dims& d = volume.dims();
  double xLo = std::numeric_limits<double>::infinity(), xHi = -xLo, yLo = xLo, yHi = -xLo;
  for (int c = 0; c < 8; ++c) {
    const glm::dvec4 v((c & 1) ? d[0] - 0.5 : -0.5, (c & 2) ? d[1] - 0.5 : -0.5,
                       (c & 4) ? d[2] - 0.5 : -0.5, 1.0);
    const glm::dvec4 h = clipFromVoxel * v;
    if (!(h.w > 1e-9 * (std::abs(h.x) + std::abs(h.y) + std::abs(h.z)))) return whole;
    // Pixel-centre coordinates: ndc x = 2·(px + ½)/width − 1, ndc y = 1 − 2·(py + ½)/height.
    const double px = 0.5 * (h.x / h.w + 1.0) * camera.width - 0.5;
    const double py = 0.5 * (1.0 - h.y / h.w) * camera.height - 0.5;
    xLo = std::min(xLo, px);
    xHi = std::max(xHi, px);
    yLo = std::min(yLo, py);
    yHi = std::max(yHi, py);
  }
  if (!std::isfinite(xLo + xHi + yLo + yHi)) return whole;
  const auto clampTo = [](double x, int n) {
    return static_cast<int>(std::clamp(x, 0.0, static_cast<double>(n)));
  };
  return {
      clampTo(std::floor(xLo) - 1.0, camera.width), clampTo(std::floor(yLo) - 1.0, camera.height),
      clampTo(std::ceil(xHi) + 2.0, camera.width), clampTo(std::ceil(yHi) + 2.0, camera.height)};
}

Result<void> checkSettings(const Camera& camera, const RenderSettings& s) {
  if (camera.width <= 0 || camera.height <= 0 || camera.width > 32768 || camera.height > 32768)
    return badUsage(
        strf("image size %dx%d is out of range (1..32768)", camera.width, camera.height));
  if (!(s.sampleStep > 0.0) || !std::isfinite(s.sampleStep))
    return badUsage("the sample step must be a positive number of voxels");
  if (!(s.terminationOpacity > 0.0) || s.terminationOpacity > 1.0)
    return badUsage("the termination opacity must lie in (0, 1]");
  return {};
}

}  // namespace

std::string_view toString(RayIsa isa) {
  return isa == RayIsa::kAvx2 ? "avx2" : "scalar";
}

std::optional<RayIsa> parseRayIsa(std::string_view s) {
  if (s == "scalar") return RayIsa::kScalar;
  if (s == "avx2") return RayIsa::kAvx2;
  return std::nullopt;
}

bool isaSupported(RayIsa isa) {
  return isa == RayIsa::kScalar || detail::cpuHasAvx2();
}

RayIsa defaultRayIsa() {
  static const RayIsa isa = [] {
    const char* env = std::getenv("DEPTHCUE_ISA");
    const RayIsa best = isaSupported(RayIsa::kAvx2) ? RayIsa::kAvx2 : RayIsa::kScalar;
    if (env && *env) {
      if (const auto forced = parseRayIsa(env); forced && isaSupported(*forced)) return *forced;
      // Said once: a forced march that is unknown or that this CPU lacks is not taken silently.
      std::fprintf(stderr,
                   "depthcue: DEPTHCUE_ISA=%s is not scalar or avx2, or not on this CPU; "
                   "marching with %s\n",
                   env, best == RayIsa::kAvx2 ? "avx2" : "scalar");
    }
    return best;
  }();
  return isa;
}

RayCaster::RayCaster(const Volume& volume, TransferFunction tf, int threads)
    : volume_(volume), grid_(volume, threads), range_(volume.valueRange()) {
  setTransferFunction(std::move(tf));
}

void RayCaster::setTransferFunction(TransferFunction tf) {
  tf_ = std::move(tf);
  const TfTable table(tf_, volume_.scaling(), range_[0], range_[1], 1.0);
  visible_ = grid_.visibleCells(table);
  distance_ = grid_.emptyDistance(visible_);
}

std::size_t RayCaster::extraBytes() const {
  return grid_.byteSize() + visible_.size() + distance_.size() +
         2 * (TfTable::kDefaultSize + 1) * sizeof(glm::vec4);
}

Result<Image> RayCaster::render(const Camera& camera, const RenderSettings& settings,
                                const SampleHooks& hooks, RenderStats* stats) const {
  const auto started = std::chrono::steady_clock::now();
  if (auto ok = checkSettings(camera, settings); !ok) return std::unexpected(ok.error());
  const glm::dvec3 spacing = volume_.spacing();
  const double minSpacing = std::min({spacing.x, spacing.y, spacing.z});
  if (!(minSpacing > 0.0) || !std::isfinite(minSpacing))
    return badInput("", "the volume's voxel spacing must be positive and finite");
  const double dt = settings.sampleStep * minSpacing;
  const auto box = volume_.worldBounds();
  if (glm::length(box[1] - box[0]) / dt > 1e8)
    return badUsage("the sample step is too small (more than 10^8 samples per ray)");
  const double ratio = dt / tf_.referenceSpacing();
  // Small enough to stay in L1 for 8-bit data (4 entries per stored level), finer otherwise.
  const int tableSize = volume_.type() == ScalarType::kU8 ? 1024 : TfTable::kDefaultSize;
  const TfTable table(tf_, volume_.scaling(), range_[0], range_[1], ratio, tableSize);

  const Frame frame{.worldFromClip = glm::inverse(camera.clipFromWorld()),
                    .voxelFromWorld = glm::inverse(volume_.worldFromVoxel()),
                    .cameraFromWorld = camera.cameraFromWorld,
                    .background = settings.background,
                    .width = camera.width,
                    .height = camera.height,
                    .footprint = boxFootprint(camera, volume_)};
  const glm::dvec2 cueRange = depthCueRange(camera, volume_, settings.depthCue);
  const DepthCueShader cue(settings.depthCue, cueRange);
  // D of the additive mode: the box's extent along the view axis (RenderSettings), in world
  // units as the step is (a viewer's camera may scale the world: cameraFromWorld is not rigid).
  double depthD = settings.additiveDepth;
  if (!(depthD > 0.0)) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    const Dims& d = volume_.dims();
    const glm::dvec3 forward = glm::normalize(
        glm::dvec3(glm::inverse(camera.cameraFromWorld) * glm::dvec4(0.0, 0.0, -1.0, 0.0)));
    for (int c = 0; c < 8; ++c) {
      const glm::dvec4 v((c & 1) ? d[0] - 0.5 : -0.5, (c & 2) ? d[1] - 0.5 : -0.5,
                         (c & 4) ? d[2] - 0.5 : -0.5, 1.0);
      const double z = glm::dot(forward, glm::dvec3(volume_.worldFromVoxel() * v));
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
    depthD = std::max(hi - lo, minSpacing);
  }

  const glm::dmat3 vfw(frame.voxelFromWorld);
  const bool extremes =
      settings.mode == CompositeMode::kMip || settings.mode == CompositeMode::kMinip;
  const bool skip = settings.emptySpaceSkipping && !hooks.mayRaiseOpacity;
  const double range = std::max(range_[1] - range_[0], 1e-30);
  detail::MarchSetup setup{
      .table = &table,
      .grid = &grid_,
      .visible = skip && !extremes ? visible_.data() : nullptr,
      .distance = skip && !extremes ? distance_.data() : nullptr,
      .skipExtremes = skip && extremes,
      .invertExtremes = volume_.scaling().slope < 0.0,
      .shading = settings.shading,
      .pre = settings.classification == Classification::kPre,
      .dt = static_cast<float>(dt),
      .invDt = static_cast<float>(1.0 / dt),
      .stepRatio = static_cast<float>(ratio),
      .termination = static_cast<float>(settings.terminationOpacity),
      .additiveNorm = static_cast<float>(dt / depthD),
      .interiorLo = interiorCells(grid_, volume_.dims(), false),
      .interiorHi = interiorCells(grid_, volume_.dims(), true),
      .voxelFromWorldLinear = glm::mat3(vfw),
      .gradientToWorld = glm::mat3(glm::transpose(vfw) * volume_.scaling().slope),
      .phong = PhongTerms::from(settings.phong, range / minSpacing),
      .cue = &cue,
      .hooks = &hooks};

  Image image(camera.width, camera.height, 4);
  // Packets take hook-free renders and seed 001's probe alone (its own samples and shade);
  // every other hook, and MIP/MinIP with the probe, take the scalar march.
  const bool probeOnly = hooks.probe && !hooks.classify && !hooks.weight && !hooks.composited &&
                         !hooks.beginRay && !hooks.endRay && !hooks.mayRaiseOpacity &&
                         !hooks.needsGradient && !hooks.wholeRay && !extremes;
  const bool packets = (!hooks.any() || probeOnly) && isa_ == RayIsa::kAvx2;
  const detail::PacketMarch packet =
      packets
          ? detail::packetMarchAvx2(volume_.type(), settings.mode, settings.classification, volume_)
          : nullptr;
  const bool hooked = hooks.any() && !(probeOnly && packet);
  if (!hooked && hooks.probe) setup.probe = hooks.probe.get();
  const TileWork work{frame, volume_, setup, image, packet};
  const TileFn fn = hooked ? pickType<true>(volume_.type(), settings.mode)
                           : pickType<false>(volume_.type(), settings.mode);
  const int tiles = ((camera.width + kTile - 1) / kTile) * ((camera.height + kTile - 1) / kTile);
  const int threads = parallelWorkers(tiles, settings.threads);
  // One cache line per worker: totals written by two cores must not share one.
  struct alignas(64) WorkerTotals {
    detail::MarchCounters counters;
    std::int64_t rays = 0;
    double cpuMs = 0;
  };
  std::vector<WorkerTotals> totals(threads);
  // One tile per chunk: tiles that miss the volume cost nearly nothing, so hand them out one
  // at a time.
  parallelFor(tiles, settings.threads, [&](std::int64_t begin, std::int64_t end, int t) {
    const double c0 = threadCpuMs();
    WorkerTotals& mine = totals[t];
    fn(work, static_cast<int>(begin), static_cast<int>(end), t, mine.counters, mine.rays);
    mine.cpuMs += threadCpuMs() - c0;
  });
  if (stats) {
    *stats = {};
    for (const WorkerTotals& w : totals) {
      stats->rays += w.rays;
      stats->samples += w.counters.samples;
      stats->skippedCells += w.counters.skippedCells;
      stats->packetRays += w.counters.packetRays;
      stats->cpuMilliseconds += w.cpuMs;
    }
    stats->milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
            .count();
  }
  return image;
}

Result<Image> renderRayCast(const Volume& volume, const TransferFunction& tf, const Camera& camera,
                            const RenderSettings& settings, const SampleHooks& hooks) {
  if (volume.empty()) return badInput("", "the volume holds no voxels");
  const RayCaster caster(volume, tf, settings.threads);
  return caster.render(camera, settings, hooks);
}

}  // namespace dc::volume
