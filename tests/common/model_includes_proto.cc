// Not built: tests/CMakeLists.txt compiles this with molecube_model's include
// path and expects the include below to fail, which proves that the model
// (common/, the simulator, the evolution engine's headers) cannot reach the
// generated protobuf headers: only molecube_codec links molecube_proto.
#include "molecube/v1/genome.pb.h"
