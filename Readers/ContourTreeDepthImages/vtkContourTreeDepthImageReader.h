// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkContourTreeDepthImageReader
 * @brief Reads one view of a layered depth image bundle (.ctdi) per time
 * step: the LDI Reader.
 *
 * The bundle's time steps are the output's time steps (ParaView's animation
 * toolbar walks them); ViewIndex picks the view. The output is the layered
 * depth image as vtkLayeredDepthImageData describes (picture in `RGBA`,
 * every branch coloured by the mean of its saddle and extremum value), ready
 * for the LDI Explorer. Truncated or corrupt bundles are rejected with an
 * error naming what is wrong; nothing is produced then.
 */
#ifndef vtkContourTreeDepthImageReader_h
#define vtkContourTreeDepthImageReader_h

#include "RaySuiteContourTreeDepthImagesReadersModule.h"
#include "vtkImageAlgorithm.h"

#include <memory>

class RAYSUITECONTOURTREEDEPTHIMAGESREADERS_EXPORT vtkContourTreeDepthImageReader
  : public vtkImageAlgorithm
{
public:
  static vtkContourTreeDepthImageReader* New();
  vtkTypeMacro(vtkContourTreeDepthImageReader, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  /// Which view of each time step (0-based).
  vtkSetClampMacro(ViewIndex, int, 0, VTK_INT_MAX);
  vtkGetMacro(ViewIndex, int);
  /// Views in the current file's first time step (after UpdateInformation).
  vtkGetMacro(NumberOfViews, int);

  /// Whether fileName is an HDF5 file with the bundle's version attribute.
  int CanReadFile(const char* fileName);

protected:
  vtkContourTreeDepthImageReader();
  ~vtkContourTreeDepthImageReader() override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* FileName = nullptr;
  int ViewIndex = 0;
  int NumberOfViews = 0;

private:
  vtkContourTreeDepthImageReader(const vtkContourTreeDepthImageReader&) = delete;
  void operator=(const vtkContourTreeDepthImageReader&) = delete;
  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
