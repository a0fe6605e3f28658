// A file of the passes layer that includes a header of the layer above it (the evaluator): it must
// not compile (tests/source_tree/upward_include.py builds it and expects that error).
#include "eval/eval.h"
#include "passes/pass.h"
