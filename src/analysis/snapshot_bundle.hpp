#pragma once
// Snapshot <-> DataBundle, so coarse-graining samples can be stored (HDF5 via
// io/) and re-analysed later with other kernel settings, bit for bit.
#include "analysis/sample_view.hpp"
#include "core/data_bundle.hpp"

namespace shz {

DataBundle snapshot_to_bundle(const Snapshot& s);
Snapshot snapshot_from_bundle(const DataBundle& b);  // throws std::runtime_error on missing/inconsistent data

}  // namespace shz
