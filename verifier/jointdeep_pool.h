#pragma once
// jointDeep's average pooling: non-overlapping pool x pool cells, stride pool.

namespace stereoped::verifier {

// in: maps x rows x cols (rows, cols multiples of pool); out: maps x rows/pool x cols/pool.
void AvgPoolForward(int maps, int rows, int cols, int pool, const float* in, float* out);
// d_out: maps x rows/pool x cols/pool; writes (not adds) d_in: maps x rows x cols.
void AvgPoolBackward(int maps, int rows, int cols, int pool, const float* d_out, float* d_in);

}  // namespace stereoped::verifier
