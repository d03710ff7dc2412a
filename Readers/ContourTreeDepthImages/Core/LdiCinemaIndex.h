// SPDX-License-Identifier: BSD-3-Clause
// A Cinema Spec D index of LDI bundles: data.csv in the database directory,
// one row per view, so that Cinema viewers (and scripts) can find a view by
// time and camera angle. Columns (Documentation/LdiBundleFormat.md):
//   time      the time step's Time
//   timestep  the time step's index in its bundle
//   view      the view's index in its time step
//   phi       camera azimuth, degrees in (-180, 180]: the angle of
//             (position - focal point) about +z, from +x
//   theta     camera elevation, degrees in [-90, 90] above the xy plane
//   FILE      the bundle holding the view, relative to the directory
#pragma once

#include "LdiBundle.h"

#include <string>
#include <vector>

namespace raysuite::ldi
{

class LdiBundleReader;

struct CinemaRow
{
  double Time = 0.0;
  std::size_t TimeStep = 0;
  std::size_t View = 0;
  double Phi = 0.0, Theta = 0.0;
  std::string File;
};

/// phi and theta (degrees, see above) of a camera; 0, 0 where the position
/// equals the focal point, phi 0 straight above or below.
void CameraAngles(const Camera& camera, double& phi, double& theta);

/// One row per view of every time step of a bundle; file is what FILE
/// says (the bundle's path relative to the Cinema directory).
std::vector<CinemaRow> MakeCinemaRows(const LdiBundleReader& reader, const std::string& file);

/// Writes directory/data.csv (creating the directory), replacing it
/// atomically, and returns its path. Numbers are written in their shortest
/// exact form, FILE quoted where it holds a comma, quote or line break.
/// Throws std::invalid_argument for an empty or absolute FILE or a
/// non-finite number, std::runtime_error when it cannot write.
std::string WriteCinemaIndex(const std::string& directory, const std::vector<CinemaRow>& rows);

} // namespace raysuite::ldi
