#pragma once

namespace shz {

struct OutputParams {
  double snapshot_interval = 1.0;    // VTU snapshot every this much lambda [rad]; 0 = none
  double timeseries_interval = 0.05; // timeseries row every this much lambda [rad]
  double settle_snapshot_interval = 0.05; // VTU snapshot interval during settling [s]; 0 = none
  long sample_snapshot_every = 1;  // store every k-th coarse-graining sample (particles + contacts) for `analyze`; 0 = none
  long vtu_pieces_from = 100000;   // on several MPI ranks, cells of >= this many particles write VTU in pieces (.pvtu)
};

struct CheckpointParams {
  double interval_s = 300.0;  // wall-clock seconds between checkpoints
  int keep = 2;               // number of checkpoints kept
};

}  // namespace shz
