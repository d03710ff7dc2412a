// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkImagePieceGather
 * @brief Point arrays of an image split over MPI ranks, assembled over the
 * whole extent.
 *
 * Every rank passes its piece; each array comes back covering the whole
 * extent (on every rank, or on rank 0 only). Overlapping pieces (ghost
 * layers) hold equal values, so their order does not matter. With one rank
 * holding the whole extent the arrays are returned as they are.
 */
#ifndef vtkImagePieceGather_h
#define vtkImagePieceGather_h

#include "vtkObject.h"
#include "vtkSmartPointer.h"

class vtkDataArray;
class vtkImageData;
class vtkMultiProcessController;

class vtkImagePieceGather : public vtkObject
{
public:
  static vtkImagePieceGather* New();
  vtkTypeMacro(vtkImagePieceGather, vtkObject);

  /// array over the whole extent; with toRootOnly, other ranks get nullptr.
  static vtkSmartPointer<vtkDataArray> Gather(vtkMultiProcessController* controller,
    vtkImageData* piece, vtkDataArray* array, const int whole[6], bool toRootOnly = false);

protected:
  vtkImagePieceGather() = default;
  ~vtkImagePieceGather() override = default;

private:
  vtkImagePieceGather(const vtkImagePieceGather&) = delete;
  void operator=(const vtkImagePieceGather&) = delete;
};

#endif
