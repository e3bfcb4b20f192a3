#pragma once
// jointDeep's average pooling: non-overlapping pool x pool cells, stride pool. It reads the conv
// maps plane by plane (maps x rows x cols) and writes the grid cell-major (grid rows x grid cols
// x maps), the layout in which the part filters' dot products are contiguous.

namespace stereoped::verifier {

// in: maps x rows x cols (rows, cols multiples of pool); out: rows/pool x cols/pool x maps;
// row_sum: room for cols floats, the caller's (the pass allocates nothing).
void AvgPoolForward(int maps, int rows, int cols, int pool, const float* in, float* out,
                    float* row_sum);
// d_out: rows/pool x cols/pool x maps; writes (not adds) d_in: maps x rows x cols.
void AvgPoolBackward(int maps, int rows, int cols, int pool, const float* d_out, float* d_in);

}  // namespace stereoped::verifier
