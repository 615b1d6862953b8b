// Every built-in stage's header, for the plugin entry point.
#pragma once

#include "nodes/geometry/NormalsNode.h"
#include "nodes/scene/CameraNode.h"
#include "nodes/scene/LightsNode.h"
#include "nodes/scene/Merge.h"
#include "nodes/shade/LightingNode.h"
#include "nodes/sink/ImageSink.h"
#include "nodes/source/MeshSource.h"
#include "nodes/transform/ModelTransform.h"
#include "nodes/transform/ProjectionTransform.h"
#include "nodes/transform/ViewTransform.h"
#include "nodes/transform/ViewportTransform.h"
#include "nodes/visibility/ZBufferNode.h"
