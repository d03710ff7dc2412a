// SPDX-License-Identifier: BSD-3-Clause
#include "pqLdiBranchesPanel.h"

#include "pqLdiFetchToClient.h"
#include "pqLdiPickedFragments.h"
#include "vtkLdiBranchTable.h"

#include "pqActiveObjects.h"
#include "pqApplicationCore.h"
#include "pqObjectBuilder.h"
#include "pqOutputPort.h"
#include "pqPipelineFilter.h"
#include "pqPipelineSource.h"
#include "pqPluginManager.h"
#include "pqServer.h"
#include "pqTimeKeeper.h"
#include "pqView.h"

#include "vtkAlgorithm.h"
#include "vtkCommand.h"
#include "vtkDataObject.h"
#include "vtkIdList.h"
#include "vtkPVDataInformation.h"
#include "vtkSMPVRepresentationProxy.h"
#include "vtkSMParaViewPipelineControllerWithRendering.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMProxyDefinitionManager.h"
#include "vtkSMSessionProxyManager.h"
#include "vtkSMSourceProxy.h"
#include "vtkSMViewProxy.h"

#include <QColorDialog>
#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPixmap>
#include <QPushButton>
#include <QSpinBox>
#include <QTimer>
#include <QTreeWidget>
#include <QVBoxLayout>

#include <cstring>
#include <functional>
#include <vector>

namespace
{
enum Request
{
  NONE = 0,
  SHOW = 1,
  HIGHLIGHT = 2,
  SIMPLIFY = 3,
  UNDO = 4,
  MOST_PERSISTENT = 5,
  SET_COLOR = 6
};

/// An explorer's chosen branch colours (id, r, g, b per branch).
std::vector<double> BranchColors(pqPipelineSource* source)
{
  std::vector<double> values;
  if (source && source->getProxy()->GetProperty("BranchColors"))
  {
    vtkSMPropertyHelper helper(source->getProxy(), "BranchColors");
    for (unsigned int i = 0; i < helper.GetNumberOfElements(); ++i)
      values.push_back(helper.GetAsDouble(i));
  }
  return values;
}

bool IsLdiSource(pqPipelineSource* source)
{
  if (!source || !source->getProxy())
    return false;
  const char* name = source->getProxy()->GetXMLName();
  return name && (std::strcmp(name, "LDIReader") == 0 || std::strcmp(name, "LDIExplorer") == 0);
}

/// False for an LDI Reader whose file holds no view (not a bundle, or unreadable).
bool HasViews(pqPipelineSource* source)
{
  vtkSMProxy* proxy = source->getProxy();
  if (std::strcmp(proxy->GetXMLName(), "LDIReader") != 0)
    return true;
  proxy->UpdatePropertyInformation();
  return vtkSMPropertyHelper(proxy, "NumberOfViews").GetAsInt() > 0;
}

bool IsExplorer(pqPipelineSource* source)
{
  return source && source->getProxy() &&
    std::strcmp(source->getProxy()->GetXMLName(), "LDIExplorer") == 0;
}

QIcon Swatch(const double rgb[3])
{
  QPixmap pixmap(12, 12);
  pixmap.fill(QColor::fromRgbF(rgb[0], rgb[1], rgb[2]));
  return QIcon(pixmap);
}
} // namespace

pqLdiBranchesPanel::pqLdiBranchesPanel(QWidget* parent)
  : Superclass(parent)
{
  this->setWindowTitle("LDI Branches");
  this->build();
  pqActiveObjects& active = pqActiveObjects::instance();
  QObject::connect(&active, &pqActiveObjects::sourceChanged, this, &pqLdiBranchesPanel::setSource);
  QObject::connect(
    &active, &pqActiveObjects::serverChanged, this, &pqLdiBranchesPanel::onServerChanged);
  // The dock is made before the plugin's proxy definitions are loaded: the
  // state proxy can only be made once they are.
  QObject::connect(pqApplicationCore::instance()->getPluginManager(),
    &pqPluginManager::pluginsUpdated, this, [this]() { this->stateProxy(); });
  this->stateProxy();
  // Closed at start (issue 24): hidden explicitly, so that showing the main
  // window does not show it, and a show before the event loop runs (a plugin
  // loaded at start-up) is refused unless an LDI source is active. Opened
  // from the View menu or when an LDI source becomes active.
  this->Superclass::setVisible(false);
  QTimer::singleShot(0, this, [this]() { this->StartingUp = false; });
  QObject::connect(
    this, &QDockWidget::visibilityChanged, this, [this](bool) { this->publishVisibility(); });
  this->setSource(active.activeSource());
}

void pqLdiBranchesPanel::setVisible(bool visible)
{
  if (visible && this->StartingUp && !this->Source)
    visible = false;
  this->Superclass::setVisible(visible);
  this->publishVisibility();
}

void pqLdiBranchesPanel::publishVisibility()
{
  this->writeState(
    [this](vtkSMProxy* state)
    {
      vtkSMPropertyHelper(state, "PanelVisible").Set(this->isVisible() ? 1 : 0);
      state->UpdateVTKObjects();
    });
}

pqLdiBranchesPanel::~pqLdiBranchesPanel()
{
  if (this->State && this->StateObserver)
    this->State->RemoveObserver(this->StateObserver);
}

void pqLdiBranchesPanel::build()
{
  auto* body = new QWidget(this);
  auto* layout = new QVBoxLayout(body);
  layout->setContentsMargins(4, 4, 4, 4);
  this->Title = new QLabel("Make an LDI Reader or LDI Explorer active.", body);
  this->Title->setWordWrap(true);
  layout->addWidget(this->Title);

  this->Tree = new QTreeWidget(body);
  this->Tree->setObjectName("BranchTree");
  this->Tree->setColumnCount(4);
  this->Tree->setHeaderLabels({ "Branch", "Persistence", "Value range", "Volume" });
  this->Tree->setSelectionMode(QAbstractItemView::ExtendedSelection);
  this->Tree->setUniformRowHeights(true);
  this->Tree->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
  layout->addWidget(this->Tree, 1);
  QObject::connect(this->Tree, &QTreeWidget::itemSelectionChanged, this,
    &pqLdiBranchesPanel::onTreeSelectionChanged);
  this->Tree->setToolTip("Double-click a branch to choose its colour");
  QObject::connect(
    this->Tree, &QTreeWidget::itemDoubleClicked, this, &pqLdiBranchesPanel::chooseColor);
  this->Picked = new pqLdiPickedFragments(body);
  layout->addWidget(this->Picked);
  QObject::connect(
    this->Picked, &pqLdiPickedFragments::picked, this, &pqLdiBranchesPanel::publishPick);

  auto button =
    [&](const char* name, const char* text, const char* tip, void (pqLdiBranchesPanel::*slot)())
  {
    auto* b = new QPushButton(text, body);
    b->setObjectName(name);
    b->setToolTip(tip);
    QObject::connect(b, &QPushButton::clicked, this, slot);
    return b;
  };
  auto* row1 = new QHBoxLayout();
  this->Show = button("ShowSelected", "Show selected",
    "A new LDI Explorer showing only the selected branches", &pqLdiBranchesPanel::showSelected);
  this->Highlight = button("HighlightSelected", "Highlight selected",
    "A new LDI Explorer drawing the selected branches in the highlight colour",
    &pqLdiBranchesPanel::highlightSelected);
  row1->addWidget(this->Show);
  row1->addWidget(this->Highlight);
  layout->addLayout(row1);
  auto* row2 = new QHBoxLayout();
  this->Simplify = button("SimplifyToSelected", "Simplify to selected",
    "A new LDI Explorer simplified to the selected branches; the others merge into their nearest "
    "kept ancestor",
    &pqLdiBranchesPanel::simplifyToSelected);
  this->Undo = button("Undo", "Undo", "Delete the active LDI Explorer and make its input active",
    &pqLdiBranchesPanel::undo);
  row2->addWidget(this->Simplify);
  row2->addWidget(this->Undo);
  layout->addLayout(row2);
  auto* row3 = new QHBoxLayout();
  this->Persistent = button("MostPersistent", "Most persistent",
    "A new LDI Explorer selecting the N most persistent branches",
    &pqLdiBranchesPanel::mostPersistent);
  this->Count = new QSpinBox(body);
  this->Count->setObjectName("MostPersistentCount");
  this->Count->setRange(1, 1 << 20);
  this->Count->setValue(8);
  this->Count->setToolTip("N, the root branch included");
  this->PersistentAction = new QComboBox(body);
  this->PersistentAction->setObjectName("MostPersistentAction");
  this->PersistentAction->addItems({ "Show", "Highlight", "Simplify" });
  this->PersistentAction->setCurrentIndex(2);
  row3->addWidget(this->Persistent);
  row3->addWidget(this->Count);
  row3->addWidget(this->PersistentAction);
  layout->addLayout(row3);
  this->StatusLabel = new QLabel(body);
  this->StatusLabel->setWordWrap(true);
  layout->addWidget(this->StatusLabel);
  this->setWidget(body);
  this->updateButtons();
}

vtkSMProxy* pqLdiBranchesPanel::stateProxy()
{
  pqServer* server = pqActiveObjects::instance().activeServer();
  if (!server)
    return nullptr;
  vtkSMSessionProxyManager* pxm = server->proxyManager();
  if (this->State && this->State->GetSessionProxyManager() != pxm)
  {
    this->State->RemoveObserver(this->StateObserver);
    this->State = nullptr;
  }
  if (!this->State)
  {
    vtkSMProxyDefinitionManager* definitions = pxm->GetProxyDefinitionManager();
    if (!definitions || !definitions->HasDefinition("misc", "LDIBranchesPanel"))
      return nullptr;
    this->State.TakeReference(pxm->NewProxy("misc", "LDIBranchesPanel"));
    if (!this->State)
      return nullptr;
    this->StateObserver = this->State->AddObserver(
      vtkCommand::PropertyModifiedEvent, this, &pqLdiBranchesPanel::onStateModified);
  }
  // After a session reset the proxy is unregistered: register it again.
  const char* registered = pxm->GetProxyName(StateGroup(), this->State);
  if (!registered || !*registered)
    pxm->RegisterProxy(StateGroup(), StateName(), this->State);
  return this->State;
}

void pqLdiBranchesPanel::onServerChanged(pqServer*)
{
  this->stateProxy();
  this->setSource(pqActiveObjects::instance().activeSource());
}

void pqLdiBranchesPanel::setSource(pqPipelineSource* source)
{
  if (this->Source)
    QObject::disconnect(this->Source.data(), nullptr, this, nullptr);
  this->Source = IsLdiSource(source) ? source : nullptr;
  this->Picked->setExplorer(this->Source);
  if (this->Source)
  {
    QObject::connect(this->Source.data(),
      QOverload<pqPipelineSource*>::of(&pqPipelineSource::dataUpdated), this,
      &pqLdiBranchesPanel::refresh);
    this->show(); // an LDI source became active: its branches are what the panel is for
    this->raise();
  }
  this->refresh();
}

void pqLdiBranchesPanel::refresh()
{
  this->Updating = true;
  this->Tree->clear();
  QString status;
  if (!this->Source)
  {
    this->Table->Clear();
    this->Title->setText("Make an LDI Reader or LDI Explorer active.");
  }
  else if (this->Source->modifiedState() == pqProxy::UNINITIALIZED)
  {
    this->Table->Clear();
    this->Title->setText(
      QString("%1: apply it to see its branches.").arg(this->Source->getSMName()));
  }
  else if (!HasViews(this->Source))
  {
    // Fetching would update a reader that failed (ParaView's GUI crashed in
    // its data-updated handlers when the panel did so during registration).
    this->Table->Clear();
    this->Title->setText(QString("%1: no readable bundle.").arg(this->Source->getSMName()));
  }
  else
  {
    const std::vector<double> chosen = BranchColors(this->Source);
    this->Table->SetBranchColors(chosen.data(), int(chosen.size() / 4));
    vtkSmartPointer<vtkDataObject> data = pqLdiFetchToClient(this->Source, 0, status);
    if (data && !this->Table->Load(data))
      status = QString("%1: %2").arg(this->Source->getSMName(), this->Table->GetError());
    else if (!data)
      this->Table->Clear();
    this->Table->SelectIds(this->Selection);
    this->Title->setText(QString("%1: %2 branches")
                           .arg(this->Source->getSMName())
                           .arg(this->Table->GetNumberOfRows()));
  }
  std::vector<QTreeWidgetItem*> items(std::size_t(this->Table->GetNumberOfRows()), nullptr);
  for (vtkIdType row = 0; row < this->Table->GetNumberOfRows(); ++row)
  {
    const vtkIdType parentRow = this->Table->GetParentRow(row);
    QTreeWidgetItem* parent =
      parentRow >= 0 && parentRow < row ? items[std::size_t(parentRow)] : nullptr;
    auto* item = parent ? new QTreeWidgetItem(parent) : new QTreeWidgetItem(this->Tree);
    double rgb[3];
    this->Table->GetColor(row, rgb);
    item->setIcon(0, Swatch(rgb));
    item->setText(0, QString::number(this->Table->GetId(row)));
    item->setData(0, Qt::UserRole, QVariant::fromValue<qlonglong>(row));
    item->setText(1, QString::number(this->Table->GetPersistence(row), 'g', 4));
    item->setText(2,
      QString("[%1, %2]")
        .arg(this->Table->GetMinimumValue(row), 0, 'g', 4)
        .arg(this->Table->GetMaximumValue(row), 0, 'g', 4));
    item->setText(3, QString::number(this->Table->GetVolume(row)));
    for (int c = 1; c < 4; ++c)
      item->setTextAlignment(c, Qt::AlignRight | Qt::AlignVCenter);
    item->setSelected(this->Table->IsRowSelected(row));
    items[std::size_t(row)] = item;
  }
  this->Tree->expandAll();
  this->Updating = false;
  this->publishRows();
  this->publishSelection();
  this->setStatus(status);
  this->updateButtons();
}

void pqLdiBranchesPanel::onTreeSelectionChanged()
{
  if (this->Updating)
    return;
  this->Table->ClearSelection();
  for (QTreeWidgetItem* item : this->Tree->selectedItems())
    this->Table->SetRowSelected(vtkIdType(item->data(0, Qt::UserRole).toLongLong()), true);
  this->Table->GetSelectedIds(this->Selection);
  this->publishSelection();
  this->updateButtons();
}

void pqLdiBranchesPanel::writeState(const std::function<void(vtkSMProxy*)>& write)
{
  if (vtkSMProxy* state = this->stateProxy())
  {
    const bool was = this->Updating;
    this->Updating = true; // our own writes are no requests
    write(state);
    this->Updating = was;
  }
}

void pqLdiBranchesPanel::publishRows()
{
  const vtkIdType n = this->Table->GetNumberOfRows();
  std::vector<vtkIdType> ids, parents, volumes;
  std::vector<double> colors, persistence, ranges;
  for (vtkIdType row = 0; row < n; ++row)
  {
    ids.push_back(this->Table->GetId(row));
    parents.push_back(this->Table->GetParentRow(row));
    volumes.push_back(this->Table->GetVolume(row));
    double rgb[3];
    this->Table->GetColor(row, rgb);
    colors.insert(colors.end(), rgb, rgb + 3);
    persistence.push_back(this->Table->GetPersistence(row));
    ranges.push_back(this->Table->GetMinimumValue(row));
    ranges.push_back(this->Table->GetMaximumValue(row));
  }
  const QByteArray name = this->Source ? this->Source->getSMName().toUtf8() : QByteArray();
  this->writeState(
    [&](vtkSMProxy* state)
    {
      auto set = [state](const char* property, const auto& values)
      {
        vtkSMPropertyHelper(state, property)
          .Set(values.data(), static_cast<unsigned int>(values.size()));
      };
      set("RowIds", ids);
      set("RowParents", parents);
      set("RowVolumes", volumes);
      set("RowColors", colors);
      set("RowPersistence", persistence);
      set("RowRanges", ranges);
      vtkSMPropertyHelper(state, "SourceName").Set(name.constData());
    });
}

void pqLdiBranchesPanel::publishPick(const QString& status)
{
  const QByteArray utf8 = status.toUtf8();
  const int pixel[2] = { this->Picked->pickedX(), this->Picked->pickedY() };
  this->writeState(
    [&](vtkSMProxy* state)
    {
      vtkSMPropertyHelper(state, "PickedPixel").Set(pixel, 2);
      vtkSMPropertyHelper(state, "PickedStatus").Set(utf8.constData());
      const auto& ids = this->Picked->branchIds();
      const auto& depths = this->Picked->depths();
      vtkSMPropertyHelper(state, "PickedBranchIds")
        .Set(ids.data(), static_cast<unsigned int>(ids.size()));
      vtkSMPropertyHelper(state, "PickedDepths")
        .Set(depths.data(), static_cast<unsigned int>(depths.size()));
    });
}

void pqLdiBranchesPanel::publishSelection()
{
  vtkNew<vtkIdList> ids;
  this->Table->GetSelectedIds(ids);
  this->writeState(
    [&](vtkSMProxy* state)
    {
      vtkSMPropertyHelper(state, "TreeSelection")
        .Set(ids->GetPointer(0), static_cast<unsigned int>(ids->GetNumberOfIds()));
    });
}

void pqLdiBranchesPanel::setStatus(const QString& text)
{
  this->StatusLabel->setText(text);
  const QByteArray utf8 = text.toUtf8();
  this->writeState(
    [&](vtkSMProxy* state) { vtkSMPropertyHelper(state, "Status").Set(utf8.constData()); });
}

void pqLdiBranchesPanel::updateButtons()
{
  const bool haveRows = this->Source && this->Table->GetNumberOfRows() > 0;
  const bool haveSelection = haveRows && this->Table->GetNumberOfSelectedRows() > 0;
  for (QPushButton* b : { this->Show, this->Highlight, this->Simplify })
    b->setEnabled(haveSelection);
  this->Persistent->setEnabled(haveRows);
  this->Undo->setEnabled(IsExplorer(this->Source));
}

void pqLdiBranchesPanel::onStateModified(vtkObject*, unsigned long, void* callData)
{
  const char* name = static_cast<const char*>(callData);
  if (this->Updating || !name)
    return;
  vtkSMProxy* state = this->State;
  if (std::strcmp(name, "SelectedIds") == 0)
  {
    vtkSMPropertyHelper helper(state, "SelectedIds");
    vtkNew<vtkIdList> ids;
    for (unsigned int i = 0; i < helper.GetNumberOfElements(); ++i)
      ids->InsertNextId(helper.GetAsIdType(i));
    // Select the tree's items, then take the selection from the tree as
    // for a user's clicks.
    this->Table->ClearSelection();
    this->Table->SelectIds(ids);
    this->Updating = true;
    this->Tree->clearSelection();
    for (QTreeWidgetItemIterator it(this->Tree); *it; ++it)
      (*it)->setSelected(
        this->Table->IsRowSelected(vtkIdType((*it)->data(0, Qt::UserRole).toLongLong())));
    this->Updating = false;
    this->onTreeSelectionChanged();
  }
  else if (std::strcmp(name, "Request") == 0 &&
    vtkSMPropertyHelper(state, "Request").GetAsInt() == SET_COLOR)
  {
    vtkSmartPointer<vtkSMProxy> keep = state;
    double rgb[3];
    vtkSMPropertyHelper(state, "ColorRgb").Get(rgb, 3);
    this->setBranchColor(vtkSMPropertyHelper(state, "ColorBranchId").GetAsIdType(), rgb);
    this->writeState([](vtkSMProxy* s) { vtkSMPropertyHelper(s, "Request").Set(NONE); });
  }
  else if (std::strcmp(name, "MostPersistentCount") == 0)
    this->Count->setValue(vtkSMPropertyHelper(state, "MostPersistentCount").GetAsInt());
  else if (std::strcmp(name, "MostPersistentAction") == 0)
    this->PersistentAction->setCurrentIndex(
      vtkSMPropertyHelper(state, "MostPersistentAction").GetAsInt());
  else if (std::strcmp(name, "Request") == 0)
  {
    const int request = vtkSMPropertyHelper(state, "Request").GetAsInt();
    if (request == NONE)
      return;
    // Keep the proxy alive and the request from re-entering.
    vtkSmartPointer<vtkSMProxy> keep = state;
    QPushButton* button = request == SHOW ? this->Show
      : request == HIGHLIGHT              ? this->Highlight
      : request == SIMPLIFY               ? this->Simplify
      : request == UNDO                   ? this->Undo
      : request == MOST_PERSISTENT        ? this->Persistent
                                          : nullptr;
    if (!button)
      this->setStatus(QString("unknown request %1").arg(request));
    else if (!button->isEnabled())
      this->setStatus(QString("'%1' is disabled").arg(button->text()));
    else
      button->click();
    this->writeState([](vtkSMProxy* proxy) { vtkSMPropertyHelper(proxy, "Request").Set(NONE); });
  }
}

void pqLdiBranchesPanel::explore(int action)
{
  if (this->Table->GetNumberOfSelectedRows() == 0)
  {
    this->setStatus("select branches in the tree first");
    return;
  }
  this->createExplorer(1, action, 0);
}

void pqLdiBranchesPanel::mostPersistent()
{
  this->createExplorer(3, this->PersistentAction->currentIndex(), this->Count->value());
}

void pqLdiBranchesPanel::createExplorer(int selectionMode, int action, int count)
{
  pqPipelineSource* input = this->Source;
  if (!input)
    return;
  vtkNew<vtkIdList> ids;
  this->Table->GetSelectedIds(ids);
  pqObjectBuilder* builder = pqApplicationCore::instance()->getObjectBuilder();
  pqPipelineSource* explorer = builder->createFilter("filters", "LDIExplorer", input, 0);
  if (!explorer)
  {
    this->setStatus("could not create an LDI Explorer");
    return;
  }
  vtkSMProxy* proxy = explorer->getProxy();
  const std::vector<double> chosen = BranchColors(input); // the colours chosen so far stay
  if (!chosen.empty())
    vtkSMPropertyHelper(proxy, "BranchColors")
      .Set(chosen.data(), static_cast<unsigned int>(chosen.size()));
  vtkSMPropertyHelper(proxy, "SelectionMode").Set(selectionMode);
  vtkSMPropertyHelper(proxy, "Action").Set(action);
  if (selectionMode == 1)
    vtkSMPropertyHelper(proxy, "BranchIds")
      .Set(ids->GetPointer(0), static_cast<unsigned int>(ids->GetNumberOfIds()));
  else
    vtkSMPropertyHelper(proxy, "SelectionCount").Set(count);
  proxy->UpdateVTKObjects();
  vtkSMSourceProxy::SafeDownCast(proxy)->UpdatePipeline(
    input->getServer()->getTimeKeeper()->getTime());
  explorer->setModifiedState(pqProxy::UNMODIFIED);

  if (pqView* view = pqActiveObjects::instance().activeView())
  {
    vtkNew<vtkSMParaViewPipelineControllerWithRendering> controller;
    vtkSMViewProxy* viewProxy = view->getViewProxy();
    if (vtkSMProxy* repr = controller->Show(vtkSMSourceProxy::SafeDownCast(proxy), 0, viewProxy))
    {
      // The picture is the RGBA array itself.
      vtkSMPVRepresentationProxy::SetScalarColoring(repr, "RGBA", vtkDataObject::POINT);
      if (repr->GetProperty("MapScalars"))
        vtkSMPropertyHelper(repr, "MapScalars").Set(0);
      repr->UpdateVTKObjects();
    }
    controller->Hide(vtkSMSourceProxy::SafeDownCast(input->getProxy()), 0, viewProxy);
    view->render();
  }
  static const char* const actions[] = { "shows", "highlights", "simplifies to" };
  const QString what = selectionMode == 0 ? QString("all branches")
    : selectionMode == 1 ? QString("%1 selected branches").arg(ids->GetNumberOfIds())
                         : QString("the %1 most persistent branches").arg(count);
  const QString message = QString("%1 %2 %3").arg(explorer->getSMName(), actions[action], what);
  pqActiveObjects::instance().setActiveSource(explorer);
  this->setStatus(message);
}

void pqLdiBranchesPanel::chooseColor(QTreeWidgetItem* item)
{
  if (!item || !this->Source)
    return;
  const vtkIdType row = vtkIdType(item->data(0, Qt::UserRole).toLongLong());
  double rgb[3];
  this->Table->GetColor(row, rgb);
  const QColor picked = QColorDialog::getColor(QColor::fromRgbF(rgb[0], rgb[1], rgb[2]), this,
    QString("Colour of branch %1").arg(this->Table->GetId(row)));
  if (picked.isValid())
  {
    const double chosen[3] = { picked.redF(), picked.greenF(), picked.blueF() };
    this->setBranchColor(this->Table->GetId(row), chosen);
  }
}

void pqLdiBranchesPanel::setBranchColor(vtkIdType id, const double rgb[3])
{
  if (!IsExplorer(this->Source))
    this->createExplorer(
      0, 0, 1); // a reader's picture is fixed: an explorer of all branches takes the colour
  if (!IsExplorer(this->Source))
    return;
  std::vector<double> chosen = BranchColors(this->Source);
  bool replaced = false;
  for (std::size_t i = 0; i + 3 < chosen.size(); i += 4)
    if (vtkIdType(chosen[i]) == id)
      std::copy(rgb, rgb + 3, chosen.begin() + std::ptrdiff_t(i + 1)), replaced = true;
  if (!replaced)
    chosen.insert(chosen.end(), { double(id), rgb[0], rgb[1], rgb[2] });
  vtkSMProxy* proxy = this->Source->getProxy();
  vtkSMPropertyHelper(proxy, "BranchColors")
    .Set(chosen.data(), static_cast<unsigned int>(chosen.size()));
  proxy->UpdateVTKObjects();
  vtkSMSourceProxy::SafeDownCast(proxy)->UpdatePipeline(
    this->Source->getServer()->getTimeKeeper()->getTime());
  if (pqView* view = pqActiveObjects::instance().activeView())
    view->render();
  this->refresh();
  this->setStatus(
    QString("%1: branch %2 in its own colour").arg(this->Source->getSMName()).arg(id));
}

void pqLdiBranchesPanel::undo()
{
  auto* explorer = qobject_cast<pqPipelineFilter*>(this->Source.data());
  if (!IsExplorer(explorer))
  {
    this->setStatus("Undo: the active source is not an LDI Explorer");
    return;
  }
  if (explorer->getNumberOfConsumers() > 0)
  {
    this->setStatus(
      QString("Undo: %1 has filters downstream; delete them first").arg(explorer->getSMName()));
    return;
  }
  pqPipelineSource* input = explorer->getInput(0);
  const QString name = explorer->getSMName();
  if (pqView* view = pqActiveObjects::instance().activeView())
    if (input)
    {
      vtkNew<vtkSMParaViewPipelineControllerWithRendering> controller;
      controller->Show(vtkSMSourceProxy::SafeDownCast(input->getProxy()), 0, view->getViewProxy());
    }
  pqActiveObjects::instance().setActiveSource(input);
  pqApplicationCore::instance()->getObjectBuilder()->destroy(explorer);
  if (pqView* view = pqActiveObjects::instance().activeView())
    view->render();
  this->setStatus(QString("Undo: deleted %1").arg(name));
}
