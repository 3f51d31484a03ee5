#include "template_menu.h"

#include <QActionGroup>
#include <QFileInfo>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QStatusBar>
#include <QVariant>

#include "document.h"

namespace keysketch::app {

namespace {

// An entry of the menu's exclusive group: checkable, named for tests and scripts.
QAction* AddChoice(QMenu* menu, QActionGroup* group, const QString& text, const QString& object_name) {
  QAction* action = menu->addAction(text);
  action->setObjectName(object_name);
  action->setCheckable(true);
  group->addAction(action);
  return action;
}

// One entry per template the document knows, bundled then the artist's own, before `end`; the entries made before
// are removed, so the list follows Document::templatesChanged.
void FillTemplateChoices(QMenu* menu, QActionGroup* group, QAction* end, Document* document) {
  for (QAction* a : menu->actions()) {
    if (a->property("template-choice").toBool()) delete a;
  }
  const std::vector<Skeleton>& templates = document->templates();
  for (size_t i = 0; i < templates.size(); ++i) {
    const QString name = QString::fromStdString(templates[i].name);
    const QString text = i < document->bundled_count()
                             ? QObject::tr("%1 (%2 joints)").arg(name).arg(templates[i].joint_count())
                             : QObject::tr("%1 (%2 joints, yours)").arg(name).arg(templates[i].joint_count());
    QAction* action = AddChoice(menu, group, text, "template-" + name);
    menu->insertAction(end, action);  // addAction put it last: move it into its place
    action->setProperty("template-choice", true);
    QObject::connect(action, &QAction::triggered, document,
                     [document, name = templates[i].name] { document->ChooseTemplate(name); });
  }
}

}  // namespace

void AddTemplateMenu(QMenuBar* bar, QStatusBar* status, Document* document, const TemplateFileActions& files) {
  QMenu* menu = bar->addMenu(QObject::tr("&Template"));
  menu->setObjectName("template-menu");
  // A template made outside the app since (on the command line, or copied into the folder) is listed when the
  // artist looks for it.
  QObject::connect(menu, &QMenu::aboutToShow, document, [document] { document->ReloadTemplatesIfChanged(); });
  auto* group = new QActionGroup(menu);
  QAction* automatic = AddChoice(menu, group, QObject::tr("&From the drawing"), "template-auto");
  automatic->setToolTip(QObject::tr("Use the template whose joints and limbs the drawing has"));
  QObject::connect(automatic, &QAction::triggered, document, [document] { document->ChooseTemplate(""); });
  menu->addSeparator();
  QAction* end = menu->addSeparator();
  FillTemplateChoices(menu, group, end, document);
  QAction* file = AddChoice(menu, group, QObject::tr("Template F&ile…"), "template-file");
  file->setToolTip(QObject::tr("Use your character's own template (keysketch template from-drawing makes one)"));
  QAction* make = menu->addAction(QObject::tr("&New Template From Keyframe…"));
  make->setObjectName("template-from-keyframe");
  make->setToolTip(
      QObject::tr("Make your character's own template from the current keyframe, drawn in its rest "
                  "pose with the limbs apart, and use it"));
  QObject::connect(make, &QAction::triggered, document, files.make_from_keyframe);
  auto* label = new QLabel(status);
  label->setObjectName("template-label");
  status->addPermanentWidget(label);
  auto refresh = [document, menu, automatic, file, make, label] {
    const io::Project& p = document->project();
    const QString name = QString::fromStdString(p.template_name);
    const QString file_name = QFileInfo(QString::fromStdString(p.template_file)).fileName();
    automatic->setChecked(p.template_auto);
    file->setChecked(!file_name.isEmpty());
    const int k = document->current();
    make->setEnabled(k >= 0 && p.keyframes[k].figure.joints_px.size() >= 2);
    for (QAction* a : menu->actions()) {
      if (a != automatic && a != file && a->isCheckable())
        a->setChecked(!p.template_auto && file_name.isEmpty() && a->objectName() == "template-" + name);
    }
    // The menu's automatic entry names the template it follows, so the choice shows where the artist looks for it.
    automatic->setText(p.template_auto ? QObject::tr("&From the drawing: %1").arg(name)
                                       : QObject::tr("&From the drawing"));
    file->setText(file_name.isEmpty() ? QObject::tr("Template F&ile…")
                                      : QObject::tr("Template F&ile: %1…").arg(file_name));
    label->setText(p.template_auto       ? QObject::tr("Template: %1 (from the drawing)").arg(name)
                   : file_name.isEmpty() ? QObject::tr("Template: %1").arg(name)
                                         : QObject::tr("Template: %1 (%2)").arg(name, file_name));
  };
  // The group checks the entry when it is triggered; a cancelled or failed choice must not leave it checked.
  QObject::connect(file, &QAction::triggered, document, [open_file = files.open_file, refresh] {
    open_file();
    refresh();
  });
  QObject::connect(document, &Document::templatesChanged, menu, [menu, group, end, document, refresh] {
    FillTemplateChoices(menu, group, end, document);
    refresh();
  });
  QObject::connect(document, &Document::changed, menu, refresh);
  QObject::connect(document, &Document::currentChanged, menu, refresh);
  refresh();
}

}  // namespace keysketch::app
