// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class pqLdiBranchesPanel
 * @brief The "LDI Branches" dock panel (thesis 4.7): the branch tree of the
 * active LDI Reader / LDI Explorer, and buttons that stack explorer steps.
 *
 * Follows the active source. When it is an LDI Reader or LDI Explorer the
 * panel fetches its output to the client (ReductionFilter + ClientServerMoveData,
 * as paraview.servermanager.Fetch does, so builtin and client-server sessions
 * behave alike), turns the branch arrays into rows with vtkLdiBranchTable and
 * shows them as a tree. Show / Highlight / Simplify selected and Most
 * persistent N create a new LDI Explorer on the active source, show it in the
 * active view and make it active; Undo deletes the active explorer and
 * activates its input.
 *
 * Below the tree it lists every fragment under a pixel of the active LDI
 * Explorer picked with ParaView's selection (pqLdiPickedFragments).
 *
 * Closed by default: it opens when an LDI Reader or Explorer becomes active
 * (or from the View menu).
 *
 * The panel keeps a state proxy (misc/LDIBranchesPanel, registered as
 * raysuite_panels/LDIBranches) that mirrors its rows and takes requests, so
 * that Python in the GUI can drive and check it.
 */
#ifndef pqLdiBranchesPanel_h
#define pqLdiBranchesPanel_h

#include <QDockWidget>
#include <QPointer>

#include <functional>

#include "vtkNew.h"
#include "vtkSmartPointer.h"
#include "vtkType.h"

class QComboBox;
class QLabel;
class QPushButton;
class QSpinBox;
class QTreeWidget;
class QTreeWidgetItem;
class pqLdiPickedFragments;
class pqPipelineSource;
class pqServer;
class vtkIdList;
class vtkLdiBranchTable;
class vtkObject;
class vtkSMProxy;

class pqLdiBranchesPanel : public QDockWidget
{
  Q_OBJECT
  typedef QDockWidget Superclass;

public:
  pqLdiBranchesPanel(QWidget* parent = nullptr);
  ~pqLdiBranchesPanel() override;

  /// Refuses to be shown at start-up unless an LDI source is active (the
  /// panel is closed by default; the View menu or an active LDI source opens it).
  void setVisible(bool visible) override;

  /// Registration group and name of the state proxy.
  static const char* StateGroup() { return "raysuite_panels"; }
  static const char* StateName() { return "LDIBranches"; }

public Q_SLOTS:
  void setSource(pqPipelineSource* source);
  /// Fetches the source's output again and rebuilds the tree.
  void refresh();
  void showSelected() { this->explore(0); }
  void highlightSelected() { this->explore(1); }
  void simplifyToSelected() { this->explore(2); }
  void mostPersistent();
  void undo();

private Q_SLOTS:
  void onTreeSelectionChanged();
  /// A colour dialog for the branch of item, then setBranchColor.
  void chooseColor(QTreeWidgetItem* item);
  void onServerChanged(pqServer* server);

private:
  void build();
  /// Creates (or re-registers) the state proxy of the active session.
  vtkSMProxy* stateProxy();
  void onStateModified(vtkObject* caller, unsigned long event, void* callData);
  /// Writes to the state proxy (if there is one) without taking it as a request.
  void writeState(const std::function<void(vtkSMProxy*)>& write);
  void publishRows();
  void publishSelection();
  void publishVisibility();
  void publishPick(const QString& status);
  void setStatus(const QString& text);
  void updateButtons();
  /// A new explorer on the active source; selectionMode 1 (ids) or 3 (most persistent).
  void createExplorer(int selectionMode, int action, int count);
  void explore(int action);
  /// The active explorer draws branch id in rgb (an explorer of all branches
  /// is made first when a reader is active).
  void setBranchColor(vtkIdType id, const double rgb[3]);

  QPointer<pqPipelineSource> Source;
  vtkNew<vtkLdiBranchTable> Table;
  /// The selection, kept across refreshes (and steps) for the ids that stay.
  vtkNew<vtkIdList> Selection;
  vtkSmartPointer<vtkSMProxy> State;
  unsigned long StateObserver = 0;
  bool Updating = false;
  bool StartingUp = true;

  QLabel* Title = nullptr;
  QTreeWidget* Tree = nullptr;
  QPushButton* Show = nullptr;
  QPushButton* Highlight = nullptr;
  QPushButton* Simplify = nullptr;
  QPushButton* Undo = nullptr;
  QPushButton* Persistent = nullptr;
  QSpinBox* Count = nullptr;
  QComboBox* PersistentAction = nullptr;
  QLabel* StatusLabel = nullptr;
  pqLdiPickedFragments* Picked = nullptr;
};

#endif
