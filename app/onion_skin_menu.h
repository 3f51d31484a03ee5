// The View menu's onion-skin options: the keyframes before and after the current one, how many on each side and
// how opaque, as Pencil2D offers them; kept in the settings from one run to the next.
#pragma once

#include <functional>

#include "canvas_widget.h"

class QMenu;

namespace keysketch::app {

// The options the user left (the defaults when none were saved).
CanvasWidget::OnionSkin ReadOnionSkin();
void WriteOnionSkin(const CanvasWidget::OnionSkin& onion);

// Adds the options to `menu` as a submenu, checked as the canvas has them. Each choice sets the canvas's onion skin
// and then calls `changed` (where the window saves them, unless it is a batch run). The actions are named
// onion-previous, onion-next, onion-count-N and onion-opacity-P.
QMenu* AddOnionSkinMenu(QMenu* menu, CanvasWidget* canvas, std::function<void()> changed);

}  // namespace keysketch::app
