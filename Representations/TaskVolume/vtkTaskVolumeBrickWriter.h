// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkTaskVolumeBrickWriter
 * @brief Writes image data's point scalars as a Task Volume brick file
 * (.tvb) for offline rendering: bricks read on demand while rendering.
 *
 * One process holds the whole image (ParaView gathers it for this writer).
 * Brick size: cells per brick edge (each brick is stored with its far
 * vertex layer). Compress: shuffle + deflate 1 per brick (smaller files,
 * slower reads). The array is the first point scalars or the one selected
 * with SetInputArrayToProcess.
 */
#ifndef vtkTaskVolumeBrickWriter_h
#define vtkTaskVolumeBrickWriter_h

#include "RaySuiteTaskVolumeRenderingModule.h"
#include "vtkWriter.h"

class RAYSUITETASKVOLUMERENDERING_EXPORT vtkTaskVolumeBrickWriter : public vtkWriter
{
public:
  static vtkTaskVolumeBrickWriter* New();
  vtkTypeMacro(vtkTaskVolumeBrickWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  vtkSetClampMacro(BrickSize, int, 1, 4096);
  vtkGetMacro(BrickSize, int);
  vtkSetMacro(Compress, bool);
  vtkGetMacro(Compress, bool);

protected:
  vtkTaskVolumeBrickWriter();
  ~vtkTaskVolumeBrickWriter() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  void WriteData() override;

  char* FileName = nullptr;
  int BrickSize = 32;
  bool Compress = false;

private:
  vtkTaskVolumeBrickWriter(const vtkTaskVolumeBrickWriter&) = delete;
  void operator=(const vtkTaskVolumeBrickWriter&) = delete;
};

#endif
