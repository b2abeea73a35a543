// The schema of an `identify` spec file (data/config_schema.h): every section and field that
// ParseIdentifySpec reads, with type, unit, default, range and doc. Numeric defaults are taken
// from the option structs themselves, so the reference cannot drift from the parser.
#pragma once

#include "data/config_schema.h"

namespace adaptune {

struct IdentifySchema {
  schema::Section root, model, serial_chain, base_parameters, feasible;
  schema::Section run, text_file, channels, axis, preprocessing, lowpass, force_lowpass, trim;
  schema::Section idim, residual_analysis, parameter;
  schema::Section oe, oe_plant, oe_plant_chain, oe_friction, cascade, oe_pd, oe_channels,
      oe_estimate, oe_options;
  IdentifySchema();
};

const IdentifySchema& IdentifySpecSchema();

}  // namespace adaptune
