// The results of one design evaluation task (a scenario's simulation, a pole check) as bytes, so
// that a distributed BatchExecutor (design/batch_executor.h) can move them between processes of
// the same build. Every field is written exactly (doubles bit for bit): a loaded result equals
// the one computed.
#pragma once

#include "design/batch_executor.h"
#include "design/design_evaluator.h"

namespace adaptune {

void SaveResult(const ScenarioResult& r, BatchWriter* w);
void LoadResult(BatchReader* in, ScenarioResult* r);
void SaveResult(const PoleCheck& r, BatchWriter* w);
void LoadResult(BatchReader* in, PoleCheck* r);

}  // namespace adaptune
