// The whole engine API for front ends (the CLI, benchmarks, tests): graphs, overrides,
// validation, topology, planner and executor.
#pragma once

#include "core/engine/Executor.h"
#include "core/engine/Graph.h"
#include "core/engine/GraphFile.h"
#include "core/engine/Overrides.h"
#include "core/engine/Planner.h"
#include "core/engine/Registry.h"
#include "core/engine/Topology.h"
#include "core/engine/Validate.h"
