// The regime labels of real runs of the paper's full channel, from their own online averages: the
// quick preset's 15° run (from a slow plug flow) and its 21° run, averaged over t = 100…200 in five
// blocks of 20. Their config.toml, series.csv and averages.h5 are committed under tests/data/regimes/
// (`make figures` writes them to build/runs/quick/; copied by hand when the model changes, with the
// averages' grids stored in single precision to keep the files small: the labels and measures read the
// same to 9 digits).
#include <catch2/catch.hpp>

#include "app/analyze.hpp"

using namespace flatchute::analysis;

namespace {
Summary regime_of(const std::string& run) {
  return analyse_run(std::string(FLATCHUTE_SOURCE_DIR) + "/tests/data/regimes/" + run, AnalyzeOptions{}).summary;
}
}  // namespace

TEST_CASE("a real 15 degree run is layered and not convective", "[regression][regime]") {
  const Summary s = regime_of("a15");
  INFO("layering " << s.get("layering").value << " ± " << s.get("layering").error << ", rolls "
                   << s.get("roll_amplitude").value << " ± " << s.get("roll_amplitude").error);
  CHECK(s.get("regime").note == "unidirectional-layered");
  CHECK(s.get("rolls_present").value == 0);
  CHECK(s.get("layering").value > 0.02);
}

TEST_CASE("a real 21 degree run from a developed flow is convective and not layered", "[regression][regime]") {
  const Summary s = regime_of("a21");
  INFO("layering " << s.get("layering").value << ", rolls " << s.get("roll_amplitude").value << " ± "
                   << s.get("roll_amplitude").error << " in " << s.get("roll_blocks_same_sign").value << " blocks");
  CHECK(s.get("regime").note == "convective");
  CHECK(s.get("rolls_present").value == 1);
  CHECK(s.get("roll_amplitude").value > 0);  // the paper's orientation: up along the walls
  CHECK(s.get("layering").value < 0.02);
}
