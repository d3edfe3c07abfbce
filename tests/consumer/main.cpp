// Sizes the seed's section 13 example through the installed engine (h2vtol::size_study) and
// again through the models alone (h2vtol::size_aircraft with the ISA air of the study), and
// exits 0 only when the sizing converged and both takeoff masses agree within 1e-6 kg.
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "h2vtol/engine/evaluation/audit.hpp"
#include "h2vtol/engine/evaluation/design.hpp"
#include "h2vtol/models/atmosphere.hpp"
#include "h2vtol/models/sizing.hpp"

int main() {
  try {
    const h2vtol::Study study = h2vtol::seed_example_study();
    const h2vtol::SizedDesign design = h2vtol::size_study(study);
    const h2vtol::SizingResult direct =
        h2vtol::size_aircraft(study.aircraft, study.mission, study.sizing,
                              h2vtol::isa_atmosphere(study.atmosphere));

    const double engine_kg = design.result.masses.total_kg;
    const double models_kg = direct.masses.total_kg;
    const double difference_kg = std::abs(engine_kg - models_kg);
    std::printf("h2vtol %s, study %s: status %s after %d iterations\n", H2VTOL_VERSION,
                study.name.c_str(),
                std::string(h2vtol::sizing_status_name(design.result.status)).c_str(),
                design.result.iterations);
    std::printf("takeoff mass: %.9f kg (size_study), %.9f kg (size_aircraft), |diff| %.3g kg\n",
                engine_kg, models_kg, difference_kg);

    if (design.result.status != h2vtol::SizingStatus::converged ||
        direct.status != h2vtol::SizingStatus::converged) {
      std::fprintf(stderr, "FAIL: the sizing did not converge\n");
      return 1;
    }
    if (!std::isfinite(engine_kg) || !(engine_kg > 0.0) || !(difference_kg <= 1e-6)) {
      std::fprintf(stderr, "FAIL: takeoff masses differ by more than 1e-6 kg\n");
      return 1;
    }
    std::printf("OK\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL: %s\n", e.what());
    return 1;
  }
}
