// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class pqLdiPickedFragments
 * @brief The LDI Branches panel's list of every fragment under a picked
 * pixel of an LDI Explorer (issue 24): pick with ParaView's own selection
 * (*Select Points On*, or a click with *Interactive Select Points On*) on the
 * explorer's picture in the render view.
 *
 * Follows the selection of the explorer it is given (the proxy's
 * SelectionChangedEvent, which the GUI's selection tools and Python's
 * SelectIDs both raise): the first selected point is a pixel (x = id mod
 * width, y = id / width); the widget sets the explorer's PickPixel, brings
 * its Picked Fragments output to the client and lists them front to back.
 */
#ifndef pqLdiPickedFragments_h
#define pqLdiPickedFragments_h

#include <QPointer>
#include <QWidget>

#include "vtkType.h"

#include <vector>

class QLabel;
class QTreeWidget;
class pqPipelineSource;
class vtkObject;

class pqLdiPickedFragments : public QWidget
{
  Q_OBJECT
  typedef QWidget Superclass;

public:
  pqLdiPickedFragments(QWidget* parent = nullptr);
  ~pqLdiPickedFragments() override;

  /// The explorer whose selection picks (null, or not an explorer: nothing).
  void setExplorer(pqPipelineSource* explorer);

  /// The pixel last picked (-1 -1 for none) and its fragments, front to back.
  int pickedX() const { return this->Pixel[0]; }
  int pickedY() const { return this->Pixel[1]; }
  const std::vector<vtkIdType>& branchIds() const { return this->BranchIds; }
  const std::vector<double>& depths() const { return this->Depths; }

Q_SIGNALS:
  void picked(const QString& status);

private:
  void onSelectionChanged(vtkObject* caller, unsigned long event, void* callData);
  /// The first selected point id of port 0's selection, or -1.
  vtkIdType selectedPoint() const;
  void pick(vtkIdType point);
  void clear(const QString& why);

  QPointer<pqPipelineSource> Explorer;
  unsigned long Observer = 0;
  int Pixel[2] = { -1, -1 };
  std::vector<vtkIdType> BranchIds;
  std::vector<double> Depths;
  QLabel* Title = nullptr;
  QTreeWidget* List = nullptr;
};

#endif
