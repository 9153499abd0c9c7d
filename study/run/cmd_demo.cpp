// depthcue demo: the main job on the built-in phantom, headless.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "study/run/commands.h"
#include "volume/phantom.h"
#include "volume/slices.h"
#include "volume/volume_info.h"

namespace dc::cli {
namespace {

struct DemoOpts {
  std::string out = "depthcue-demo";
  int size = 128;
};

int runDemo(const DemoOpts& o) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec)
    return report(Error{ErrorCode::kIo, "cannot create output folder: " + ec.message(), o.out});
  const auto t0 = std::chrono::steady_clock::now();
  std::fprintf(stderr, "[demo] building the head phantom at %d^3\n", o.size);
  auto ph = makeHeadPhantom({o.size, o.size, o.size});
  if (!ph) return report(ph.error());
  const Volume& vol = ph->volume;
  nlohmann::json info = volumeInfo(vol);
  info["features_unit"] = nlohmann::json::array();
  for (const auto& f : ph->featuresUnit) info["features_unit"].push_back({f.x, f.y, f.z});
  const std::string infoPath = (fs::path(o.out) / "phantom_info.json").string();
  {
    std::ofstream f(infoPath);
    f << info.dump(2) << "\n";
    if (!f) return report(Error{ErrorCode::kIo, "cannot write", infoPath});
  }
  std::fprintf(stderr, "[demo] wrote %s\n", infoPath.c_str());
  const glm::ivec3 centre(o.size / 2);
  const std::string slicesPath = (fs::path(o.out) / "phantom_slices.png").string();
  if (auto w = writeImage(slicesPath, orthogonalSlices(vol, centre, Window{-1000, 2500})); !w) {
    return report(w.error());
  }
  std::fprintf(stderr, "[demo] wrote %s\n", slicesPath.c_str());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "[demo] done in %.2f s; results in %s\n", s, o.out.c_str());
  return 0;
}

}  // namespace

void registerDemo(Registry& r) {
  auto o = std::make_shared<DemoOpts>();
  CLI::App* sub = r.app.add_subcommand("demo", "run the main job headless on the built-in phantom");
  sub->add_option("--out", o->out, "output folder")->capture_default_str();
  sub->add_option("--size", o->size, "phantom size N (N^3 voxels)")
      ->check(CLI::Range(8, 1024))
      ->capture_default_str();
  sub->callback([o, &sel = r.selected] { sel = [o] { return runDemo(*o); }; });
}

}  // namespace dc::cli
