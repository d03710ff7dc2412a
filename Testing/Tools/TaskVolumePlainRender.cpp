// SPDX-License-Identifier: BSD-3-Clause
// The plain Task Volume reference (Testing/Core/TaskVolumePlainReference.h:
// written from the equations, nothing shared with BlockRayCaster) as a
// command, so that benchmarks can score ParaView's and Task Volume's
// pictures against it (issue 22):
//
//   raysuite_task_volume_plain_render SCENE.txt VOLUME.f32 OUT.f32
//
// SCENE.txt holds "key values..." lines: dims, origin, spacing (the grid;
// VOLUME.f32 its values, x fastest), eye, focus, up, angle, parallel,
// scale, size (W H; the camera), step (the sample distance), tf (low high
// unit entries, then one "r g b a" line per entry: straight colour, opacity
// per unit length) and threads. OUT.f32 receives the premultiplied RGBA,
// row 0 at the bottom, as float32.
#include "TaskVolumePlainReference.h"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

using namespace raysuite::tv::plain;

namespace
{

struct Scene
{
  PlainGrid Grid{};
  PlainTf Tf{};
  PlainCamera Camera{};
  double Step = 0.5;
  int Threads = 1;
};

template <int N>
void ReadValues(std::istringstream& line, double (&values)[N])
{
  for (double& v : values)
    line >> v;
}

Scene ReadScene(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot read " + path);
  Scene s;
  std::string text;
  while (std::getline(in, text))
  {
    std::istringstream line(text);
    std::string key;
    if (!(line >> key))
      continue; // an empty line
    if (key == "dims")
      line >> s.Grid.N[0] >> s.Grid.N[1] >> s.Grid.N[2];
    else if (key == "origin")
      ReadValues(line, s.Grid.Origin);
    else if (key == "spacing")
      ReadValues(line, s.Grid.Spacing);
    else if (key == "eye")
      ReadValues(line, s.Camera.Eye);
    else if (key == "focus")
      ReadValues(line, s.Camera.Focus);
    else if (key == "up")
      ReadValues(line, s.Camera.Up);
    else if (key == "angle")
      line >> s.Camera.AngleDegrees;
    else if (key == "parallel")
      line >> s.Camera.Parallel;
    else if (key == "scale")
      line >> s.Camera.ParallelScale;
    else if (key == "size")
      line >> s.Camera.W >> s.Camera.H;
    else if (key == "step")
      line >> s.Step;
    else if (key == "threads")
      line >> s.Threads;
    else if (key == "tf")
    {
      int entries = 0;
      line >> s.Tf.Low >> s.Tf.High >> s.Tf.Unit >> entries;
      s.Tf.Rgba.resize(std::size_t(entries));
      for (auto& e : s.Tf.Rgba)
        in >> e[0] >> e[1] >> e[2] >> e[3];
    }
    if (line.fail())
      throw std::runtime_error("bad line in " + path + ": " + text);
  }
  if (s.Tf.Rgba.size() < 2 || s.Camera.W < 1 || s.Camera.H < 1 || !(s.Step > 0))
    throw std::runtime_error(path + ": needs tf (2 entries or more), size and a positive step");
  return s;
}

std::vector<float> ReadVolume(const std::string& path, std::size_t count)
{
  std::ifstream in(path, std::ios::binary);
  std::vector<float> values(count);
  in.read(reinterpret_cast<char*>(values.data()), std::streamsize(count * sizeof(float)));
  if (!in || in.gcount() != std::streamsize(count * sizeof(float)))
    throw std::runtime_error(path + " does not hold " + std::to_string(count) + " float32 values");
  return values;
}

/// The rows split into one band per thread.
PlainImage Render(const Scene& s)
{
  PlainImage image;
  image.W = s.Camera.W, image.H = s.Camera.H;
  image.Rgba.assign(std::size_t(4 * image.W * image.H), 0.0);
  std::vector<std::thread> threads;
  const int n = std::max(1, s.Threads);
  for (int t = 0; t < n; ++t)
    threads.emplace_back(
      [&, t]
      {
        PlainRayCastRows(
          s.Grid, s.Tf, s.Camera, s.Step, {}, image.H * t / n, image.H * (t + 1) / n, image);
      });
  for (auto& t : threads)
    t.join();
  return image;
}

} // namespace

int main(int argc, char** argv)
{
  if (argc != 4)
  {
    std::cerr << "usage: " << argv[0] << " SCENE.txt VOLUME.f32 OUT.f32\n";
    return 2;
  }
  try
  {
    Scene s = ReadScene(argv[1]);
    s.Grid.Values = ReadVolume(argv[2], std::size_t(s.Grid.N[0] * s.Grid.N[1] * s.Grid.N[2]));
    const auto start = std::chrono::steady_clock::now();
    const PlainImage image = Render(s);
    const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::vector<float> out(image.Rgba.begin(), image.Rgba.end());
    std::ofstream(argv[3], std::ios::binary)
      .write(
        reinterpret_cast<const char*>(out.data()), std::streamsize(out.size() * sizeof(float)));
    std::printf("plain reference %dx%d at step %g: %.1f s on %d threads\n", image.W, image.H,
      s.Step, seconds, s.Threads);
  }
  catch (const std::exception& e)
  {
    std::cerr << "raysuite_task_volume_plain_render: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
