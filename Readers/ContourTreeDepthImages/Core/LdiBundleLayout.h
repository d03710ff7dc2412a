// SPDX-License-Identifier: BSD-3-Clause
// Names of the groups, datasets and attributes of an LDI bundle file, in
// one place for the writer and the reader (and the tests); the layout is
// documented in Documentation/LdiBundleFormat.md.
#pragma once

#include "LdiBundle.h"

#include <cstdio>
#include <string>

namespace raysuite::ldi::layout
{

/// What the writer writes by default (WriteOptions::FormatVersion) and the
/// oldest version the reader still reads.
constexpr int FormatVersion = 2;
constexpr int OldestFormatVersion = 1;

// Root group
constexpr const char* VersionAttribute = "raysuite_ldi_format_version";
constexpr const char* CreatorAttribute = "creator";
constexpr const char* TimeStepsGroup = "timesteps";

// /timesteps/<index>
constexpr const char* TimeAttribute = "time";
constexpr const char* BranchesGroup = "branches";
constexpr const char* ViewsGroup = "views";

// /timesteps/<index>/views/<index>
constexpr const char* CountsDataset = "counts";
constexpr const char* DepthDataset = "depth";
constexpr const char* BranchIdsDataset = "branch_ids";
constexpr const char* NormalsDataset = "normals";
constexpr const char* ScalarsDataset = "scalars";
constexpr const char* EncodingAttribute = "encoding";
constexpr const char* Quantized16Encoding = "quantized16";
constexpr const char* Float32Encoding = "float32";

// Version 2, on depth and normals (see LdiFragmentCoding.h): the stored
// values are zig-zag residuals of the neighbour prediction, in layer-major
// or pixel order.
constexpr const char* PredictionAttribute = "prediction";
constexpr const char* NeighboursPrediction = "neighbours";
constexpr const char* OrderAttribute = "order";
constexpr const char* LayerOrder = "layer";
constexpr const char* PixelOrder = "pixel";

/// On a dataset of integers that may be negative: the stored (unsigned)
/// values are value - value_offset.
constexpr const char* ValueOffsetAttribute = "value_offset";

/// Camera attributes of a view group (VTK's camera, named after Camera's
/// members).
struct CameraVectorAttribute
{
  const char* Name;
  double (Camera::*Member)[3];
};
inline constexpr CameraVectorAttribute CameraVectors[] = {
  { "position", &Camera::Position },
  { "focal_point", &Camera::FocalPoint },
  { "view_up", &Camera::ViewUp },
};
struct CameraRealAttribute
{
  const char* Name;
  double Camera::*Member;
};
inline constexpr CameraRealAttribute CameraReals[] = {
  { "view_angle", &Camera::ViewAngle },
  { "parallel_scale", &Camera::ParallelScale },
  { "near", &Camera::Near },
  { "far", &Camera::Far },
};
constexpr const char* ParallelAttribute = "parallel"; ///< int32 0 or 1
constexpr const char* WidthAttribute = "width";
constexpr const char* HeightAttribute = "height";

/// One 1-D dataset per Branch field in /timesteps/<index>/branches.
struct BranchIntegerColumn
{
  const char* Name;
  std::int64_t Branch::*Member;
};
inline constexpr BranchIntegerColumn BranchIntegers[] = {
  { "id", &Branch::Id },
  { "parent", &Branch::Parent },
  { "saddle_vertex", &Branch::SaddleVertex },
  { "extremum_vertex", &Branch::ExtremumVertex },
  { "volume", &Branch::Volume },
};
constexpr const char* BranchDepthColumn = "depth"; ///< Branch::Depth (int32)
struct BranchRealColumn
{
  const char* Name;
  double Branch::*Member;
};
inline constexpr BranchRealColumn BranchReals[] = {
  { "saddle_value", &Branch::SaddleValue },
  { "extremum_value", &Branch::ExtremumValue },
  { "persistence", &Branch::Persistence },
};

/// Group name of time step or view i: six digits, zero-padded (more from
/// a million on), so that names sort like indices.
inline std::string IndexName(std::size_t i)
{
  char name[32];
  std::snprintf(name, sizeof(name), "%06zu", i);
  return name;
}

inline std::string TimeStepPath(std::size_t step)
{
  return std::string("/") + TimeStepsGroup + "/" + IndexName(step);
}

inline std::string ViewPath(std::size_t step, std::size_t view)
{
  return TimeStepPath(step) + "/" + ViewsGroup + "/" + IndexName(view);
}

} // namespace raysuite::ldi::layout
