#pragma once
// XDMF (version 3) description of the snapshots in run.h5: a temporal collection of Polyvertex grids,
// one per snapshot, with the particle attributes, so that ParaView (Xdmf3 reader) opens the run as a
// time series. The XML only points into the HDF5 file (hyperslabs of the /snapshots arrays); write it
// again (atomically) after each snapshot, as the array extents it states grow.
#include <string>
#include <vector>

#include "io/run_writer.h"

namespace rockdem {

// `h5_name` is the HDF5 file as the XDMF file should name it (normally its file name: both lie side
// by side). Attributes: radius, id, broken_bonds (scalars), velocity (vector).
std::string xdmf_text(const std::string& h5_name, const std::vector<SnapshotInfo>& snapshots);
void write_xdmf(const std::string& xdmf_path, const std::string& h5_name, const std::vector<SnapshotInfo>& snapshots);

}  // namespace rockdem
