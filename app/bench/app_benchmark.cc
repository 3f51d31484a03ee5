// From a click on a suggestion thumbnail to the repainted views (issue: ≤ 16 ms for `human`): the click's whole
// path — pin, re-rank every keyframe, re-optimize them together, rebuild the animation — and then a synchronous
// repaint of the canvas, both pose views and the suggestions. Offscreen, the example project (8 keyframes).
#include <benchmark/benchmark.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QTest>
#include <QTimer>
#include <algorithm>
#include <ctime>

#include "main_window.h"

namespace {

keysketch::app::MainWindow* Window() {
  static keysketch::app::MainWindow* window = [] {
    auto* w = new keysketch::app::MainWindow(KEYSKETCH_TEMPLATE_DIR);
    w->resize(1400, 900);
    w->show();
    if (!w->OpenProject(KEYSKETCH_SOURCE_DIR "/examples/jumping-jacks.keysketch")) std::abort();
    w->document()->SetCurrent(3);
    QApplication::processEvents();
    return w;
  }();
  return window;
}

void RepaintViews(keysketch::app::MainWindow* w) {
  w->canvas()->repaint();
  w->front_view()->repaint();
  w->orbit_view()->repaint();
  w->suggestions()->repaint();
}

// A click on the first thumbnail, then the repaint; the next iteration's click flips the same bone back.
void BM_ClickThumbnailToRepaint(benchmark::State& state) {
  keysketch::app::MainWindow* w = Window();
  for (auto _ : state) {
    auto* strip = w->suggestions();
    QTest::mouseClick(strip, Qt::LeftButton, Qt::NoModifier, strip->ThumbnailRect(0).center());
    RepaintViews(w);
  }
  state.counters["optimizer_ms"] = w->document()->evaluation().optimizer_seconds * 1e3;
}
BENCHMARK(BM_ClickThumbnailToRepaint)->Unit(benchmark::kMillisecond);

// The same without the optimizer (the project's "optimize" off), to show where the time goes.
void BM_ClickThumbnailToRepaintUnoptimized(benchmark::State& state) {
  keysketch::app::MainWindow* w = Window();
  w->document()->Edit("no optimize", [](keysketch::io::Project& p) {
    p.optimize = false;
    return true;
  });
  for (auto _ : state) {
    auto* strip = w->suggestions();
    QTest::mouseClick(strip, Qt::LeftButton, Qt::NoModifier, strip->ThumbnailRect(0).center());
    RepaintViews(w);
  }
  w->document()->undo_stack()->undo();
}
BENCHMARK(BM_ClickThumbnailToRepaintUnoptimized)->Unit(benchmark::kMillisecond);

// Re-evaluating the project from its drawings (labeling, reconstruction, ranking of every keyframe), without the
// optimizer, and the optimizer's warm re-solve alone (a squashiness slider tick).
void BM_EvaluateUnoptimized(benchmark::State& state) {
  keysketch::app::MainWindow* w = Window();
  auto shot = keysketch::Shot::Create("human", KEYSKETCH_TEMPLATE_DIR);
  keysketch::io::Project project = w->document()->project();
  project.optimize = false;
  int tick = 0;
  for (auto _ : state) {
    // A joint nudged by a thousandth of a pixel: the drawings changed, so everything is recomputed.
    project.keyframes[0].figure.joints_px[0].x() += (tick++ % 2 ? 1e-3 : -1e-3);
    benchmark::DoNotOptimize((*shot)->Update(project));
  }
}
BENCHMARK(BM_EvaluateUnoptimized)->Unit(benchmark::kMillisecond);

void BM_SquashinessTick(benchmark::State& state) {
  keysketch::app::MainWindow* w = Window();
  auto shot = keysketch::Shot::Create("human", KEYSKETCH_TEMPLATE_DIR);
  keysketch::io::Project project = w->document()->project();
  project.optimize = true;  // the unoptimized benchmark before turns it off in the window's project
  (*shot)->Update(project);
  int tick = 0;
  for (auto _ : state) {
    project.squashiness = 0.3 + 0.01 * (1 + tick++ % 20);
    (*shot)->Update(project);
  }
}
BENCHMARK(BM_SquashinessTick)->Unit(benchmark::kMillisecond);

// An A4 page imported while the window keeps answering: the longest gap between two ticks of a 2 ms timer on the
// event loop during the import (the issue asks for no stall over 50 ms), beside the import's own time.
void BM_ImportA4KeepsTheWindowAnswering(benchmark::State& state) {
  double longest_ms = 0;
  for (auto _ : state) {
    keysketch::app::MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.SetBatch(true);
    QElapsedTimer since;
    QTimer tick;
    double longest = 0;
    QObject::connect(&tick, &QTimer::timeout, [&] {
      longest = std::max(longest, static_cast<double>(since.nsecsElapsed()) / 1e6);
      since.restart();
    });
    tick.start(2);
    since.start();
    w.ImportImages({KEYSKETCH_SOURCE_DIR "/examples/scans/a4-ballpoint.jpg"});
    tick.stop();
    if (w.document()->project().keyframes.size() != 1) state.SkipWithError("the page did not import");
    longest_ms = std::max(longest_ms, longest);
  }
  state.counters["longest_stall_ms"] = longest_ms;
}
BENCHMARK(BM_ImportA4KeepsTheWindowAnswering)->Unit(benchmark::kMillisecond)->UseRealTime();

// Playback of the example at 60 fps in real time, painted as the event loop paints (issue: no dropped frame): the
// frames skipped because one came late, the frames painted in the orbit view, and the CPU time the window spent
// a frame (the benchmark's CPU time over the frames).
void BM_PlaybackAt60fps(benchmark::State& state) {
  keysketch::app::MainWindow* w = Window();
  w->document()->Edit("60 fps", [](keysketch::io::Project& p) {
    p.fps = 60;
    return true;
  });
  struct PaintCounter : QObject {
    int paints = 0;
    bool eventFilter(QObject*, QEvent* e) override {
      paints += e->type() == QEvent::Paint;
      return false;
    }
  } counter;
  w->orbit_view()->installEventFilter(&counter);
  const auto& keys = w->document()->project().keyframes;
  const int frames = keys.back().frame - keys.front().frame + 1;
  int dropped = 0, runs = 0;
  double cpu_s = 0;
  for (auto _ : state) {
    w->SetFrame(keys.front().frame);
    QApplication::processEvents();
    // The event loop runs as in the app (sleeping between frames); a 2 ms check ends it on the last frame.
    QEventLoop loop;
    QTimer check;
    check.setTimerType(Qt::PreciseTimer);
    QObject::connect(&check, &QTimer::timeout, [&] {
      if (w->frame() >= keys.back().frame) loop.quit();
    });
    const std::clock_t cpu0 = std::clock();
    w->SetPlaying(true);
    check.start(2);
    loop.exec();
    QApplication::processEvents();  // the last frame's paint
    cpu_s += static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
    w->SetPlaying(false);
    dropped += w->frames_dropped();
    ++runs;
  }
  w->orbit_view()->removeEventFilter(&counter);
  w->document()->undo_stack()->undo();
  state.counters["frames"] = frames;
  state.counters["dropped_frames"] = dropped;
  state.counters["painted_per_frame"] = static_cast<double>(counter.paints) / (runs * frames);
  state.counters["cpu_ms_per_frame"] = cpu_s * 1e3 / (runs * frames);
}
BENCHMARK(BM_PlaybackAt60fps)->Unit(benchmark::kMillisecond)->UseRealTime();

// The repaint alone.
void BM_RepaintViews(benchmark::State& state) {
  keysketch::app::MainWindow* w = Window();
  for (auto _ : state) RepaintViews(w);
}
BENCHMARK(BM_RepaintViews)->Unit(benchmark::kMillisecond);

void BM_RepaintEach(benchmark::State& state) {
  keysketch::app::MainWindow* w = Window();
  QWidget* widgets[] = {w->canvas(), w->front_view(), w->orbit_view(), w->suggestions()};
  QWidget* one = widgets[state.range(0)];
  for (auto _ : state) one->repaint();
}
BENCHMARK(BM_RepaintEach)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", qgetenv("QT_QPA_PLATFORM").isEmpty() ? "offscreen" : qgetenv("QT_QPA_PLATFORM"));
  QApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
