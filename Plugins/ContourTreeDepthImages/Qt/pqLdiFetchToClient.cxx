// SPDX-License-Identifier: BSD-3-Clause
#include "pqLdiFetchToClient.h"

#include "pqPipelineSource.h"
#include "pqServer.h"
#include "pqTimeKeeper.h"

#include "vtkAlgorithm.h"
#include "vtkDataObject.h"
#include "vtkPVDataInformation.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMSessionProxyManager.h"
#include "vtkSMSourceProxy.h"

vtkSmartPointer<vtkDataObject> pqLdiFetchToClient(
  pqPipelineSource* source, int port, QString& error)
{
  vtkSMSessionProxyManager* pxm = source->proxyManager();
  vtkSmartPointer<vtkSMSourceProxy> reducer;
  reducer.TakeReference(
    vtkSMSourceProxy::SafeDownCast(pxm->NewProxy("filters", "ReductionFilter")));
  vtkSmartPointer<vtkSMSourceProxy> mover;
  mover.TakeReference(
    vtkSMSourceProxy::SafeDownCast(pxm->NewProxy("filters", "ClientServerMoveData")));
  if (!reducer || !mover)
  {
    error = "ParaView has no ReductionFilter / ClientServerMoveData proxy";
    return nullptr;
  }
  double time = 0;
  if (pqServer* server = source->getServer())
    time = server->getTimeKeeper()->getTime();
  vtkSMPropertyHelper(reducer, "Input").Set(source->getProxy(), static_cast<unsigned int>(port));
  vtkSMPropertyHelper(reducer, "PassThrough").Set(0);
  reducer->UpdateVTKObjects();
  reducer->UpdatePipeline(time);
  vtkPVDataInformation* info = reducer->GetDataInformation(0);
  vtkSMPropertyHelper(mover, "Input").Set(reducer);
  vtkSMPropertyHelper(mover, "OutputDataType").Set(info->GetDataSetType());
  vtkSMPropertyHelper(mover, "WholeExtent").Set(info->GetExtent(), 6);
  mover->UpdateVTKObjects();
  mover->UpdatePipeline(time);
  auto* algorithm = vtkAlgorithm::SafeDownCast(mover->GetClientSideObject());
  vtkDataObject* output = algorithm ? algorithm->GetOutputDataObject(0) : nullptr;
  if (!output)
  {
    error = "no data came to the client";
    return nullptr;
  }
  vtkSmartPointer<vtkDataObject> copy;
  copy.TakeReference(output->NewInstance());
  copy->ShallowCopy(output);
  return copy;
}
