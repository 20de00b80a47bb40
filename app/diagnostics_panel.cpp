#include "app/diagnostics_panel.hpp"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTreeWidget>
#include <QVBoxLayout>

namespace meshlit {

DiagnosticsPanel::DiagnosticsPanel(QWidget* parent) : QWidget(parent) {
  auto* top = new QVBoxLayout(this);
  rows_ = new QTreeWidget(this);
  rows_->setColumnCount(2);
  rows_->setHeaderLabels({"kind", "count"});
  rows_->setRootIsDecorated(false);
  rows_->header()->setSectionResizeMode(0, QHeaderView::Stretch);
  rows_->header()->setSectionResizeMode(1, QHeaderView::ResizeToContents);
  rows_->header()->setStretchLastSection(false);
  top->addWidget(rows_);
  what_ = new QLabel(this);
  what_->setWordWrap(true);
  top->addWidget(what_);
  where_ = new QLabel(this);
  where_->setWordWrap(true);
  where_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  top->addWidget(where_);
  auto* buttons = new QHBoxLayout;
  previous_ = new QPushButton("Previous", this);
  next_ = new QPushButton("Next", this);
  buttons->addWidget(previous_);
  buttons->addWidget(next_);
  top->addLayout(buttons);
  connect(rows_, &QTreeWidget::currentItemChanged, this, [this](QTreeWidgetItem* item) {
    if (!syncing_ && item) select(rows_->indexOfTopLevelItem(item), 0);
  });
  connect(next_, &QPushButton::clicked, this, [this] { next(); });
  connect(previous_, &QPushButton::clicked, this, [this] { previous(); });
  clear();
}

void DiagnosticsPanel::set_diagnostics(std::vector<Diagnostic> rows) {
  clear();
  diagnostics_ = std::move(rows);
  syncing_ = true;
  for (const Diagnostic& d : diagnostics_) {
    auto* item = new QTreeWidgetItem({QString::fromStdString(d.kind), QString::number(d.count)});
    item->setToolTip(0, QString::fromStdString(d.what));
    item->setTextAlignment(1, Qt::AlignRight | Qt::AlignVCenter);
    // Nothing to step through: shown, greyed, not selectable.
    if (d.instances.empty()) item->setFlags(Qt::NoItemFlags);
    rows_->addTopLevelItem(item);
  }
  syncing_ = false;
}

void DiagnosticsPanel::set_status(const QString& text) {
  if (row_ < 0) what_->setText(text);
}

void DiagnosticsPanel::clear() {
  syncing_ = true;
  rows_->clear();
  syncing_ = false;
  diagnostics_.clear();
  row_ = instance_ = -1;
  show_current();
  emit selected(nullptr);
}

void DiagnosticsPanel::select(int row, int instance) {
  if (row < 0 || row >= int(diagnostics_.size()) || diagnostics_[row].instances.empty()) return;
  const int n = int(diagnostics_[row].instances.size());
  row_ = row;
  instance_ = ((instance % n) + n) % n;
  syncing_ = true;
  rows_->setCurrentItem(rows_->topLevelItem(row));
  syncing_ = false;
  show_current();
  emit selected(&diagnostics_[row_].instances[instance_]);
}

void DiagnosticsPanel::next() {
  if (row_ >= 0) select(row_, instance_ + 1);
}

void DiagnosticsPanel::previous() {
  if (row_ >= 0) select(row_, instance_ - 1);
}

void DiagnosticsPanel::show_current() {
  const bool any = row_ >= 0;
  next_->setEnabled(any && diagnostics_[row_].instances.size() > 1);
  previous_->setEnabled(any && diagnostics_[row_].instances.size() > 1);
  if (!any) {
    what_->setText(diagnostics_.empty() ? "No mesh." : "Select a row to see its first instance.");
    where_->clear();
    return;
  }
  const Diagnostic& d = diagnostics_[row_];
  what_->setText(QString::fromStdString(d.what));
  QString where = QString("%1 of %2: %3")
                      .arg(instance_ + 1)
                      .arg(d.count)
                      .arg(QString::fromStdString(d.instances[instance_].label));
  if (d.instances.size() < d.count)
    where += QString(" (the first %1 are listed)").arg(d.instances.size());
  where_->setText(where);
}

}  // namespace meshlit
