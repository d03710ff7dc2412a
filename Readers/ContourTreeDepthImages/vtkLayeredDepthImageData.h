// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkLayeredDepthImageData
 * @brief A layered depth image as vtkImageData, the data the LDI Reader and
 * the LDI Explorer pass down the pipeline.
 *
 * A Width x Height x 1 image (one point per pixel, row 0 at the bottom) with
 * point arrays `RGBA` (the composited picture), `FragmentCount` and `Depth`
 * (front-most fragment, NaN where the ray met nothing); field data holds
 * the fragments in compressed-row order (`FragmentDepth`, `FragmentBranch`,
 * `FragmentNormal` (spheremap codes), optionally `FragmentScalar`), the
 * branches (`LdiBranch<member>`) and the camera (`Camera<member>`).
 */
#ifndef vtkLayeredDepthImageData_h
#define vtkLayeredDepthImageData_h

#include "vtkObject.h"

#include "LdiBundle.h"

#include <string>
#include <vector>

class vtkImageData;

class vtkLayeredDepthImageData : public vtkObject
{
public:
  static vtkLayeredDepthImageData* New();
  vtkTypeMacro(vtkLayeredDepthImageData, vtkObject);

  /// Fills image (replacing its contents) with view, branches and rgba
  /// (Width*Height*4 bytes).
  static void Store(const raysuite::ldi::View& view,
    const std::vector<raysuite::ldi::Branch>& branches, const std::vector<std::uint8_t>& rgba,
    vtkImageData* image);

  /// Reads them back; returns what is missing or inconsistent ("" if fine).
  static std::string Load(
    vtkImageData* image, raysuite::ldi::View& view, std::vector<raysuite::ldi::Branch>& branches);

protected:
  vtkLayeredDepthImageData() = default;
  ~vtkLayeredDepthImageData() override = default;

private:
  vtkLayeredDepthImageData(const vtkLayeredDepthImageData&) = delete;
  void operator=(const vtkLayeredDepthImageData&) = delete;
};

#endif
