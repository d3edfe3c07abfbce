#pragma once
// A study: what a study file says, after defaults and overrides, as the models' parameter structs.
#include <string>
#include <vector>

#include "h2vtol/models/aircraft.hpp"
#include "h2vtol/models/atmosphere.hpp"
#include "h2vtol/models/mission.hpp"
#include "h2vtol/models/sizing.hpp"

namespace h2vtol {

struct Requirements {
  double min_thrust_to_weight = 1.5;  // seed 12.4
};

// Coefficients of eq. (52): the published AeroStak fit, or the fuel_cell.polarization.* fields.
enum class PolarizationPreset { aerostak_200w, custom };

// Every numeric and choice field of a study: what one sample copies and varies. Plain data
// (no strings, no heap), so a per-sample copy is a memcpy.
struct ModelParams {
  AircraftParams aircraft{};
  MissionParams mission{};
  SizingParams sizing{};
  AtmosphereParams atmosphere{};
  Requirements requirements{};
  PolarizationPreset polarization_preset = PolarizationPreset::aerostak_200w;
};

struct Study : ModelParams {
  std::string name;
  std::string description;

  std::string source_path;              // the file it came from ("" when built in code)
  std::vector<std::string> fields_set;  // dotted paths given in the file or by --set
};

// "path=value" overrides, as given to --set.
struct Override {
  std::string path;
  std::string value;
};

// A study with every field at its default (the seed's section 13 values where it gives them).
Study default_study();

// Reads a TOML study file, applies the overrides, validates every field against the field table
// and the models' validators. Throws InputError whose message names the file, the line where
// known, the field, its value and the allowed range.
Study load_study(const std::string& path, const std::vector<Override>& overrides = {});

// The same from TOML text (source_name is used in messages).
Study parse_study(const std::string& toml_text, const std::string& source_name,
                  const std::vector<Override>& overrides = {});

// Parses "path=value" (the --set syntax). Throws InputError.
Override parse_override(const std::string& text);

// The air of the study's atmosphere.
Air study_air(const Study& study);

}  // namespace h2vtol
