// The schema of a pipeline file (`adaptune pipeline PIPELINE.yaml`, docs/pipeline.md;
// data/config_schema.h): the steps, each naming its input file (checked by that file's own
// schema when the step runs: docs/config/simulate.md, docs/config/design.md) and its overrides.
#pragma once

#include "data/config_schema.h"

namespace adaptune {

struct PipelineSchema {
  schema::Section root, simulate, identify, design, emit, poles;
  PipelineSchema();
};

const PipelineSchema& PipelineFileSchema();

}  // namespace adaptune
