// depthcue info FILE: a JSON summary of a volume.
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "study/run/commands.h"
#include "study/run/option_checks.h"
#include "volume/data_units.h"
#include "volume/volume_info.h"
#include "volume/volume_io.h"

namespace dc::study::cli {
using namespace dc::volume;

void registerInfo(Registry& r) {
  struct Opts {
    std::string source;
    std::vector<double> spacing;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = r.app.add_subcommand("info",
                                       "print a volume's dims, spacing, type, range and "
                                       "histogram as JSON");
  sub->add_option("source", o->source, "volume file, folder or phantom:head[:N]")->required();
  sub->add_option("--spacing", o->spacing, "voxel spacing X,Y,Z (for raw slice series)")
      ->delimiter(',')
      ->expected(3)
      ->check(realIn(1e-6, 1e6));
  sub->callback([o, &sel = r.selected] {
    sel = [o] {
      LoadOptions opts;
      if (o->spacing.size() == 3)
        opts.spacing = glm::dvec3(o->spacing[0], o->spacing[1], o->spacing[2]);
      auto vol = openVolume(o->source, opts);
      if (!vol) return report(vol.error());
      nlohmann::json j = volumeInfo(*vol);
      const DataUnits units = detectDataUnits(*vol);
      j["data_units"] = toJson(units);
      std::printf("%s\n", j.dump(2).c_str());
      noteOnSuccess("[units] " + o->source + ": " + describe(units));
      if (vol->nonFiniteCount() > 0)
        std::fprintf(stderr, "[info] %s: %lld of %lld voxels are NaN or infinite%s\n",
                     o->source.c_str(), static_cast<long long>(vol->nonFiniteCount()),
                     static_cast<long long>(vol->voxelCount()),
                     vol->nonFiniteCount() == vol->voxelCount() ? " (no finite voxel)"
                                                                : " (outside the data)");
      return 0;
    };
  });
}

}  // namespace dc::study::cli
