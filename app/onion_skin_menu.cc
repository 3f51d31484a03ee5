#include "onion_skin_menu.h"

#include <QActionGroup>
#include <QMenu>
#include <QSettings>
#include <cmath>

namespace keysketch::app {

CanvasWidget::OnionSkin ReadOnionSkin() {
  const QSettings settings;
  CanvasWidget::OnionSkin onion;
  onion.previous = settings.value("onion/previous", onion.previous).toBool();
  onion.next = settings.value("onion/next", onion.next).toBool();
  onion.count = std::clamp(settings.value("onion/count", onion.count).toInt(), 1, 3);
  onion.opacity = std::clamp(settings.value("onion/opacity", onion.opacity).toDouble(), 0.05, 1.0);
  return onion;
}

void WriteOnionSkin(const CanvasWidget::OnionSkin& onion) {
  QSettings settings;
  settings.setValue("onion/previous", onion.previous);
  settings.setValue("onion/next", onion.next);
  settings.setValue("onion/count", onion.count);
  settings.setValue("onion/opacity", onion.opacity);
}

QMenu* AddOnionSkinMenu(QMenu* menu, CanvasWidget* canvas, std::function<void()> changed) {
  QMenu* options = menu->addMenu(QObject::tr("Onion skin &options"));
  const CanvasWidget::OnionSkin now = canvas->onion_skin();
  // Each action changes one field of the canvas's options, read afresh so the choices add up.
  auto change = [canvas, changed](auto edit) {
    return [canvas, changed, edit](bool checked) {
      CanvasWidget::OnionSkin onion = canvas->onion_skin();
      edit(onion, checked);
      canvas->SetOnionSkin(onion);
      if (!canvas->lightbox()) canvas->SetLightbox(true);  // choosing what to see means wanting to see it
      if (changed) changed();
    };
  };
  QAction* previous = options->addAction(QObject::tr("&Previous keyframes (blue)"));
  previous->setObjectName("onion-previous");
  previous->setCheckable(true);
  previous->setChecked(now.previous);
  QObject::connect(previous, &QAction::triggered, canvas,
                   change([](CanvasWidget::OnionSkin& o, bool on) { o.previous = on; }));
  QAction* next = options->addAction(QObject::tr("&Next keyframes (green)"));
  next->setObjectName("onion-next");
  next->setCheckable(true);
  next->setChecked(now.next);
  QObject::connect(next, &QAction::triggered, canvas, change([](CanvasWidget::OnionSkin& o, bool on) { o.next = on; }));
  options->addSeparator();
  auto* counts = new QActionGroup(options);
  for (int n = 1; n <= 3; ++n) {
    QAction* a = options->addAction(n == 1 ? QObject::tr("&1 keyframe each side")
                                           : QObject::tr("&%1 keyframes each side").arg(n));
    a->setObjectName(QString("onion-count-%1").arg(n));
    a->setCheckable(true);
    a->setChecked(now.count == n);
    counts->addAction(a);
    QObject::connect(a, &QAction::triggered, canvas, change([n](CanvasWidget::OnionSkin& o, bool) { o.count = n; }));
  }
  options->addSeparator();
  auto* opacities = new QActionGroup(options);
  for (int percent : {25, 50, 75}) {
    QAction* a = options->addAction(QObject::tr("Opacity %1%").arg(percent));
    a->setObjectName(QString("onion-opacity-%1").arg(percent));
    a->setCheckable(true);
    a->setChecked(std::lround(now.opacity * 100) == percent);
    opacities->addAction(a);
    QObject::connect(a, &QAction::triggered, canvas,
                     change([percent](CanvasWidget::OnionSkin& o, bool) { o.opacity = percent / 100.0; }));
  }
  return options;
}

}  // namespace keysketch::app
