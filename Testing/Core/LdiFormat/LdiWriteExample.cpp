// SPDX-License-Identifier: BSD-3-Clause
// Writes a small synthetic LDI bundle (two time steps, three views) and its
// Cinema index: for h5dump checks of the layout and as an example of the
// writer's use. Usage: RaySuiteLdiWriteExample <directory>
#include "LdiBundleReader.h"
#include "LdiBundleWriter.h"
#include "LdiCinemaIndex.h"
#include "LdiTestData.h"

#include <cstdio>
#include <exception>
#include <filesystem>

int main(int argc, char** argv)
{
  using namespace raysuite::ldi;
  if (argc != 2)
  {
    std::fprintf(stderr, "usage: %s <directory>\n", argv[0]);
    return 2;
  }
  try
  {
    std::filesystem::create_directories(argv[1]);
    const std::string bundle = (std::filesystem::path(argv[1]) / "example.h5").string();
    {
      LdiBundleWriter writer(bundle);
      for (const TimeStep& step : { testing::MakeTimeStep(0.0, 12, { { 8, 6 }, { 4, 4 } }, 1),
             testing::MakeTimeStep(0.5, 300, { { 8, 6 } }, 2) })
      {
        for (const ViewStorage& s : writer.AppendTimeStep(step))
        {
          std::printf("time step %zu view %zu: %llu fragments, %llu bytes in memory, %llu packed, "
                      "%llu stored\n",
            s.TimeStep, s.View, static_cast<unsigned long long>(s.Fragments),
            static_cast<unsigned long long>(s.MemoryBytes),
            static_cast<unsigned long long>(s.PackedBytes),
            static_cast<unsigned long long>(s.StoredBytes));
        }
      }
    }
    const std::string csv =
      WriteCinemaIndex(argv[1], MakeCinemaRows(LdiBundleReader(bundle), "example.h5"));
    std::printf("%s\n%s\n", bundle.c_str(), csv.c_str());
  }
  catch (const std::exception& error)
  {
    std::fprintf(stderr, "%s\n", error.what());
    return 1;
  }
  return 0;
}
