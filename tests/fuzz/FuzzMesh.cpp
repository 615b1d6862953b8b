// libFuzzer target: the bytes as an .obj, .off, .ply and .stl file through readMeshFile.
#include "tests/fuzz/FuzzTargets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    rf::fuzz::meshInput(data, size);
    return 0;
}
