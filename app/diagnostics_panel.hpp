#pragma once
// The app's Diagnostics panel: what meshlit-info finds in the mesh, a row per kind with its
// count (meshio/diagnostics.hpp). Selecting a row selects its first instance; Next and
// Previous step through the others. The window frames and highlights the selected instance
// (`selected`); the panel itself draws nothing.

#include <vector>

#include <QWidget>

#include "meshio/diagnostics.hpp"

class QLabel;
class QPushButton;
class QTreeWidget;

namespace meshlit {

class DiagnosticsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit DiagnosticsPanel(QWidget* parent = nullptr);
  void set_diagnostics(std::vector<Diagnostic> rows);  // shows them, nothing selected
  void clear();
  void set_status(const QString& text);  // shown while nothing is selected
  // Selects instance `instance` of row `row` (wrapping around); a row without instances
  // selects nothing.
  void select(int row, int instance = 0);
  void next();
  void previous();

  QTreeWidget* rows() const { return rows_; }
  QPushButton* next_button() const { return next_; }
  QPushButton* previous_button() const { return previous_; }
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
  int current_row() const { return row_; }
  int current_instance() const { return instance_; }

 signals:
  // The instance to frame and highlight, or nullptr when none is selected. Valid until the
  // next set_diagnostics or clear.
  void selected(const FaultInstance* instance);

 private:
  void show_current();

  std::vector<Diagnostic> diagnostics_;
  QTreeWidget* rows_;
  QPushButton *next_, *previous_;
  QLabel *where_, *what_;
  int row_ = -1, instance_ = -1;
  bool syncing_ = false;
};

}  // namespace meshlit
