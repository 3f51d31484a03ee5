#include "template_menu.h"

#include <QActionGroup>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QStatusBar>

#include "document.h"

namespace keysketch::app {

void AddTemplateMenu(QMenuBar* bar, QStatusBar* status, Document* document) {
  QMenu* menu = bar->addMenu(QObject::tr("&Template"));
  auto* group = new QActionGroup(menu);
  QAction* automatic = menu->addAction(QObject::tr("&From the drawing"));
  automatic->setObjectName("template-auto");
  automatic->setToolTip(QObject::tr("Use the template whose joints and limbs the drawing has"));
  automatic->setCheckable(true);
  group->addAction(automatic);
  QObject::connect(automatic, &QAction::triggered, document, [document] { document->ChooseTemplate(""); });
  menu->addSeparator();
  for (const Skeleton& skeleton : document->templates()) {
    const QString name = QString::fromStdString(skeleton.name);
    QAction* action = menu->addAction(QObject::tr("%1 (%2 joints)").arg(name).arg(skeleton.joint_count()));
    action->setObjectName("template-" + name);
    action->setCheckable(true);
    group->addAction(action);
    QObject::connect(action, &QAction::triggered, document,
                     [document, name = skeleton.name] { document->ChooseTemplate(name); });
  }
  auto* label = new QLabel(status);
  label->setObjectName("template-label");
  status->addPermanentWidget(label);
  auto refresh = [document, menu, automatic, label] {
    const io::Project& p = document->project();
    const QString name = QString::fromStdString(p.template_name);
    automatic->setChecked(p.template_auto);
    for (QAction* a : menu->actions()) {
      if (a != automatic && a->isCheckable()) a->setChecked(!p.template_auto && a->objectName() == "template-" + name);
    }
    // The menu's automatic entry names the template it follows, so the choice shows where the artist looks for it.
    automatic->setText(p.template_auto ? QObject::tr("&From the drawing: %1").arg(name)
                                       : QObject::tr("&From the drawing"));
    label->setText(p.template_auto ? QObject::tr("Template: %1 (from the drawing)").arg(name)
                                   : QObject::tr("Template: %1").arg(name));
  };
  QObject::connect(document, &Document::changed, menu, refresh);
  refresh();
}

}  // namespace keysketch::app
