// SPDX-License-Identifier: BSD-3-Clause
// The data of an LDI source's output port on the client, for the GUI's LDI
// panels (builtin and client-server sessions alike).
#ifndef pqLdiFetchToClient_h
#define pqLdiFetchToClient_h

#include "vtkSmartPointer.h"

#include <QString>

class pqPipelineSource;
class vtkDataObject;

/// The data of source's output port on the client, the way
/// paraview.servermanager.Fetch brings it: a ReductionFilter (rank 0's
/// output: every rank of the reader holds the whole image) and a
/// ClientServerMoveData. Null with error set on failure.
vtkSmartPointer<vtkDataObject> pqLdiFetchToClient(
  pqPipelineSource* source, int port, QString& error);

#endif
