// Every built-in stage's header, for the plugin entry point.
#pragma once

#include "nodes/sink/ImageSink.h"
