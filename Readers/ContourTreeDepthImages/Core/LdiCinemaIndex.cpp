// SPDX-License-Identifier: BSD-3-Clause
#include "LdiCinemaIndex.h"

#include "LdiBundleReader.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace raysuite::ldi
{
namespace
{
std::string Number(double value)
{
  if (!std::isfinite(value))
  {
    throw std::invalid_argument("Cinema index: a time or angle is NaN or infinite");
  }
  char text[64];
  const auto result = std::to_chars(text, text + sizeof(text), value);
  return std::string(text, result.ptr);
}

std::string CsvField(const std::string& value)
{
  if (value.find_first_of(",\"\r\n") == std::string::npos)
  {
    return value;
  }
  std::string quoted = "\"";
  for (const char c : value)
  {
    quoted += c;
    if (c == '"')
    {
      quoted += '"';
    }
  }
  return quoted + "\"";
}
} // namespace

void CameraAngles(const Camera& camera, double& phi, double& theta)
{
  const double x = camera.Position[0] - camera.FocalPoint[0];
  const double y = camera.Position[1] - camera.FocalPoint[1];
  const double z = camera.Position[2] - camera.FocalPoint[2];
  const double degrees = 180.0 / 3.14159265358979323846;
  phi = (x == 0.0 && y == 0.0) ? 0.0 : std::atan2(y, x) * degrees;
  theta = (x == 0.0 && y == 0.0 && z == 0.0) ? 0.0 : std::atan2(z, std::hypot(x, y)) * degrees;
  if (phi == -180.0)
  {
    phi = 180.0;
  }
}

std::vector<CinemaRow> MakeCinemaRows(const LdiBundleReader& reader, const std::string& file)
{
  std::vector<CinemaRow> rows;
  const std::vector<TimeStepInfo>& steps = reader.GetTimeStepInfos();
  for (std::size_t s = 0; s < steps.size(); ++s)
  {
    for (std::size_t v = 0; v < steps[s].Views.size(); ++v)
    {
      CinemaRow row;
      row.Time = steps[s].Time;
      row.TimeStep = s;
      row.View = v;
      CameraAngles(steps[s].Views[v].Cam, row.Phi, row.Theta);
      row.File = file;
      rows.push_back(row);
    }
  }
  return rows;
}

std::string WriteCinemaIndex(const std::string& directory, const std::vector<CinemaRow>& rows)
{
  std::string text = "time,timestep,view,phi,theta,FILE\n";
  for (const CinemaRow& row : rows)
  {
    if (row.File.empty() || std::filesystem::path(row.File).is_absolute())
    {
      throw std::invalid_argument(
        "Cinema index: FILE '" + row.File + "' must be a path relative to the database directory");
    }
    text += Number(row.Time) + "," + std::to_string(row.TimeStep) + "," + std::to_string(row.View) +
      "," + Number(row.Phi) + "," + Number(row.Theta) + "," + CsvField(row.File) + "\n";
  }
  const std::filesystem::path dir(directory);
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error)
  {
    throw std::runtime_error(
      "Cinema index: cannot create directory '" + directory + "': " + error.message());
  }
  const std::filesystem::path target = dir / "data.csv";
  const std::filesystem::path temporary = dir / "data.csv.tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out)
    {
      throw std::runtime_error("Cinema index: cannot write '" + temporary.string() + "'");
    }
  }
  std::filesystem::rename(temporary, target, error);
  if (error)
  {
    throw std::runtime_error(
      "Cinema index: cannot replace '" + target.string() + "': " + error.message());
  }
  return target.string();
}

} // namespace raysuite::ldi
