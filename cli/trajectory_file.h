// The trajectory writer is the front ends' shared one (api/trajectory_file.h), named here too.
#pragma once

#include "api/trajectory_file.h"

namespace obsverify::cli {

using api::ArrayTrajectoryLimit;
using api::CheckTrajectoryRows;
using api::CheckTrajectorySize;
using api::CsvTrajectoryLimit;
using api::kArrayBytesPerRow;
using api::kCsvBytesPerColumn;
using api::kDefaultTrajectoryBytes;
using api::kTrajectoryCsvColumns;
using api::TrajectoryFile;
using api::TrajectoryIoError;
using api::TrajectoryLimit;
using api::TrajectoryLimitMessage;
using api::TrajectoryRows;

}  // namespace obsverify::cli
