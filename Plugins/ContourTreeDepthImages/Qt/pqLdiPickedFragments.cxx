// SPDX-License-Identifier: BSD-3-Clause
#include "pqLdiPickedFragments.h"

#include "pqLdiFetchToClient.h"

#include "pqPipelineSource.h"
#include "pqServer.h"
#include "pqTimeKeeper.h"

#include "vtkCommand.h"
#include "vtkDataObject.h"
#include "vtkPVDataInformation.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMSourceProxy.h"
#include "vtkTable.h"

#include <QHeaderView>
#include <QLabel>
#include <QTreeWidget>
#include <QVBoxLayout>

#include <cstring>

pqLdiPickedFragments::pqLdiPickedFragments(QWidget* parent)
  : Superclass(parent)
{
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  this->Title = new QLabel(this);
  this->Title->setWordWrap(true);
  this->Title->setToolTip(
    "Select a point of an LDI Explorer's picture in the render view "
    "(Select Points On, or Interactive Select Points On) to list its fragments");
  layout->addWidget(this->Title);
  this->List = new QTreeWidget(this);
  this->List->setObjectName("PickedFragments");
  this->List->setRootIsDecorated(false);
  this->List->setColumnCount(4);
  this->List->setHeaderLabels({ "Depth", "Branch", "Persistence", "Value range" });
  this->List->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
  layout->addWidget(this->List);
  this->clear("Fragments under a pixel: select a point of an LDI Explorer's picture.");
}

pqLdiPickedFragments::~pqLdiPickedFragments()
{
  this->setExplorer(nullptr);
}

void pqLdiPickedFragments::setExplorer(pqPipelineSource* explorer)
{
  if (this->Explorer && this->Observer)
    this->Explorer->getProxy()->RemoveObserver(this->Observer);
  this->Observer = 0;
  const bool isExplorer =
    explorer && std::strcmp(explorer->getProxy()->GetXMLName(), "LDIExplorer") == 0;
  this->Explorer = isExplorer ? explorer : nullptr;
  if (this->Explorer)
    this->Observer = this->Explorer->getProxy()->AddObserver(
      vtkCommand::SelectionChangedEvent, this, &pqLdiPickedFragments::onSelectionChanged);
  this->clear(isExplorer ? "Select a point of the explorer's picture to list its fragments."
                         : "Fragments under a pixel: make an LDI Explorer active.");
}

void pqLdiPickedFragments::onSelectionChanged(vtkObject*, unsigned long, void* callData)
{
  const unsigned int port = callData ? *static_cast<unsigned int*>(callData) : 0;
  if (port == 0 && this->Explorer)
    this->pick(this->selectedPoint());
}

vtkIdType pqLdiPickedFragments::selectedPoint() const
{
  auto* proxy = vtkSMSourceProxy::SafeDownCast(this->Explorer->getProxy());
  vtkSMProxy* selection = proxy ? proxy->GetSelectionInput(0) : nullptr;
  // ParaView 5.11 wraps every selection in an AppendSelections of sources.
  if (selection && std::strcmp(selection->GetXMLName(), "AppendSelections") == 0)
  {
    vtkSMPropertyHelper inputs(selection, "Input");
    selection = inputs.GetNumberOfElements() > 0 ? inputs.GetAsProxy(0) : nullptr;
  }
  // Point selections on a picture are (process, index) pairs.
  if (!selection || std::strcmp(selection->GetXMLName(), "IDSelectionSource") != 0 ||
    vtkSMPropertyHelper(selection, "FieldType").GetAsInt() != 1 /* points */)
    return -1;
  vtkSMPropertyHelper ids(selection, "IDs");
  return ids.GetNumberOfElements() >= 2 ? ids.GetAsIdType(1) : -1;
}

void pqLdiPickedFragments::pick(vtkIdType point)
{
  auto* proxy = vtkSMSourceProxy::SafeDownCast(this->Explorer->getProxy());
  const int* extent = proxy->GetDataInformation(0)->GetExtent();
  const vtkIdType width = extent[1] - extent[0] + 1, height = extent[3] - extent[2] + 1;
  if (point < 0 || width < 1 || point >= width * height)
  {
    this->clear("The selection is no point of the explorer's picture.");
    return;
  }
  this->Pixel[0] = int(point % width), this->Pixel[1] = int(point / width);
  vtkSMPropertyHelper(proxy, "PickPixel").Set(this->Pixel, 2);
  proxy->UpdateVTKObjects();
  proxy->UpdatePipeline(this->Explorer->getServer()->getTimeKeeper()->getTime());
  QString error;
  const vtkSmartPointer<vtkDataObject> fetched = pqLdiFetchToClient(this->Explorer, 1, error);
  vtkTable* table = vtkTable::SafeDownCast(fetched);
  this->List->clear();
  this->BranchIds.clear();
  this->Depths.clear();
  const vtkIdType rows = table ? table->GetNumberOfRows() : 0;
  for (vtkIdType r = 0; r < rows; ++r)
  {
    this->Depths.push_back(table->GetValueByName(r, "Depth").ToDouble());
    this->BranchIds.push_back(table->GetValueByName(r, "BranchId").ToTypeInt64());
    auto* item = new QTreeWidgetItem(this->List);
    item->setText(0, QString::number(this->Depths.back(), 'g', 5));
    item->setText(1, QString::number(this->BranchIds.back()));
    item->setText(2, QString::number(table->GetValueByName(r, "Persistence").ToDouble(), 'g', 4));
    item->setText(3,
      QString("[%1, %2]")
        .arg(table->GetValueByName(r, "ValueLow").ToDouble(), 0, 'g', 4)
        .arg(table->GetValueByName(r, "ValueHigh").ToDouble(), 0, 'g', 4));
  }
  const QString status = table ? QString("Pixel (%1, %2): %3 fragments, front to back.")
                                   .arg(this->Pixel[0])
                                   .arg(this->Pixel[1])
                                   .arg(rows)
                               : QString("Picked fragments: %1").arg(error);
  this->Title->setText(status);
  Q_EMIT this->picked(status);
}

void pqLdiPickedFragments::clear(const QString& why)
{
  this->Pixel[0] = this->Pixel[1] = -1;
  this->BranchIds.clear();
  this->Depths.clear();
  this->List->clear();
  this->Title->setText(why);
}
