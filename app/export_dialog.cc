#include "export_dialog.h"

#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QSpinBox>
#include <algorithm>

namespace keysketch::app {
ExportDialog::ExportDialog(double fps, int first, int last, QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("Export animation"));
  fps_ = new QDoubleSpinBox;
  fps_->setRange(1, 240);
  fps_->setDecimals(3);  // 23.976 and 29.97 as well as 24 and 30
  fps_->setValue(fps);
  fps_->setSuffix(tr(" fps"));
  first_ = new QSpinBox;
  last_ = new QSpinBox;
  for (QSpinBox* box : {first_, last_}) box->setRange(first, last);
  first_->setValue(first);
  last_->setValue(last);
  summary_ = new QLabel;
  auto* form = new QFormLayout;
  form->addRow(tr("Frames per second"), fps_);
  form->addRow(tr("From frame"), first_);
  form->addRow(tr("To frame"), last_);
  form->addRow(summary_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  form->addRow(buttons);
  setLayout(form);
  // The range stays the right way round: each end limits the other.
  connect(first_, &QSpinBox::valueChanged, this, [this](int f) {
    if (last_->value() < f) last_->setValue(f);
    UpdateSummary();
  });
  connect(last_, &QSpinBox::valueChanged, this, [this](int f) {
    if (first_->value() > f) first_->setValue(f);
    UpdateSummary();
  });
  connect(fps_, &QDoubleSpinBox::valueChanged, this, &ExportDialog::UpdateSummary);
  UpdateSummary();
}

void ExportDialog::UpdateSummary() {
  const int frames = last_->value() - first_->value() + 1;
  summary_->setText(tr("%1 frames, %2 s").arg(frames).arg(frames / fps_->value(), 0, 'f', 2));
}

ExportOptions ExportDialog::options() const {
  ExportOptions options;
  options.fps = fps_->value();
  options.first_frame = first_->value();
  options.last_frame = last_->value();
  return options;
}

std::optional<ExportOptions> ExportDialog::Ask(const Document& document, QWidget* parent) {
  const io::Project& p = document.project();
  const ShotResult& e = document.evaluation();
  std::optional<int> first, last;
  for (size_t k = 0; k < e.keyframes.size() && k < p.keyframes.size(); ++k) {
    if (!e.keyframes[k].posed) continue;
    if (!first) first = p.keyframes[k].frame;
    last = p.keyframes[k].frame;
  }
  if (!first) return ExportOptions{};  // the export says there is nothing to export
  ExportDialog dialog(p.fps, *first, *last, parent);
  if (dialog.exec() != QDialog::Accepted) return std::nullopt;
  return dialog.options();
}

}  // namespace keysketch::app
