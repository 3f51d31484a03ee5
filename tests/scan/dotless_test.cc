// The scan reader on stick figures drawn without dots (docs/scanning.md, "Figures without dots"): plain lines, a
// loop for the head, joints where the lines end, branch and bend. The truth is the drawing's own joints, drawn here
// with OpenCV's line and circle, not the reader's earlier output.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "keysketch/scan/scan.h"
#include "synthetic.h"

namespace keysketch::testing {
namespace {

using ::testing::HasSubstr;

// A stick figure as people draw it (the `stick` template: arms from the neck, legs from the pelvis), page pixels.
struct StickDrawing {
  std::map<std::string, cv::Point2d> joints = {
      {"pelvis", {1000, 1400}},  {"neck", {1000, 800}},    {"head", {1000, 640}},    {"l_elbow", {1250, 1000}},
      {"l_wrist", {1200, 1250}}, {"r_elbow", {750, 1000}}, {"r_wrist", {820, 1230}}, {"l_knee", {1150, 1800}},
      {"l_ankle", {1050, 2180}}, {"r_knee", {850, 1800}},  {"r_ankle", {950, 2180}}};
  std::vector<std::pair<std::string, std::string>> lines = {
      {"pelvis", "neck"},   {"neck", "l_elbow"},   {"l_elbow", "l_wrist"}, {"neck", "r_elbow"},  {"r_elbow", "r_wrist"},
      {"pelvis", "l_knee"}, {"l_knee", "l_ankle"}, {"pelvis", "r_knee"},   {"r_knee", "r_ankle"}};
  double head_radius = 90, line_width = 6;
  std::vector<std::string> dotted;  // joints drawn with a dot as well

  std::string Png() const {
    cv::Mat page(2500, 2000, CV_8UC3, cv::Scalar(250, 250, 250));
    const cv::Scalar ink(40, 40, 40);
    const int width = static_cast<int>(line_width);
    for (const auto& [a, b] : lines) cv::line(page, joints.at(a), joints.at(b), ink, width, cv::LINE_AA);
    const cv::Point2d head = joints.at("head"), neck = joints.at("neck");
    // The neck's line stops at the loop.
    cv::line(page, neck, head + (neck - head) * (head_radius / cv::norm(neck - head)), ink, width, cv::LINE_AA);
    cv::circle(page, head, static_cast<int>(head_radius), ink, width, cv::LINE_AA);
    for (const std::string& j : dotted) cv::circle(page, joints.at(j), 3 * width, ink, cv::FILLED, cv::LINE_AA);
    std::vector<unsigned char> png;
    cv::imencode(".png", page, png);
    return {png.begin(), png.end()};
  }
};

Result<std::vector<Figure>> Scan(const StickDrawing& drawing, const Skeleton& skeleton) {
  scan::ScanOptions options;
  options.joint_count = skeleton.joint_count();
  options.template_name = skeleton.name;
  options.label_with = &skeleton;
  return scan::ScanImageBytes(drawing.Png(), "stick.png", options);
}

// Each joint found is a drawn joint within `tolerance_px`, one for one, and the bones join the drawn pairs.
void ExpectTheDrawing(const Figure& found, const StickDrawing& drawing, double tolerance_px) {
  ASSERT_EQ(found.joints_px.size(), drawing.joints.size());
  std::vector<std::string> name(found.joints_px.size());
  for (size_t j = 0; j < found.joints_px.size(); ++j) {
    double nearest = 1e9;
    for (const auto& [n, p] : drawing.joints) {
      const double d = std::hypot(found.joints_px[j].x() - p.x, found.joints_px[j].y() - p.y);
      if (d < nearest) nearest = d, name[j] = n;
    }
    EXPECT_LT(nearest, tolerance_px) << "joint " << j << " nearest " << name[j];
  }
  std::set<std::set<std::string>> bones, drawn;
  for (const auto& [a, b] : found.bones) bones.insert({name[a], name[b]});
  for (const auto& [a, b] : drawing.lines) drawn.insert({a, b});
  drawn.insert({"neck", "head"});
  EXPECT_EQ(bones, drawn);
}

TEST(ScanDotless, AStickFigureIsReadFromItsLinesBendsAndHeadLoop) {
  const StickDrawing drawing;
  Result<std::vector<Figure>> found = Scan(drawing, LoadBundled("stick"));
  ASSERT_TRUE(found) << found.error();
  ASSERT_EQ(found->size(), 1u);
  // Within 0.6 line widths (2.6 px measured, at a line's round end): the head at the loop's centre, branch points
  // where the lines cross, bends where the pieces fitted either side meet.
  ExpectTheDrawing((*found)[0], drawing, 0.6 * drawing.line_width);
}

TEST(ScanDotless, AStraightLimbIsRefusedUntilItsJointIsDotted) {
  StickDrawing drawing;
  const cv::Point2d neck = drawing.joints["neck"], wrist = drawing.joints["r_wrist"];
  drawing.joints["r_elbow"] = neck + 0.55 * (wrist - neck);  // the right arm drawn straight
  const Skeleton stick = LoadBundled("stick");
  Result<std::vector<Figure>> found = Scan(drawing, stick);
  ASSERT_FALSE(found);
  EXPECT_THAT(found.error(), HasSubstr("runs straight where template `stick` has 1 joint: bend it there or draw a "
                                       "dot at the joint"));
  drawing.dotted = {"r_elbow"};
  found = Scan(drawing, stick);
  ASSERT_TRUE(found) << found.error();
  ExpectTheDrawing((*found)[0], drawing, 0.6 * drawing.line_width);
}

// A knee bent by `degrees` from the thigh's line, the shin 390 px long.
StickDrawing WithLeftKneeBentBy(double degrees) {
  StickDrawing drawing;
  const cv::Point2d pelvis = drawing.joints["pelvis"], knee = drawing.joints["l_knee"];
  const double along = std::atan2(knee.y - pelvis.y, knee.x - pelvis.x) + degrees * M_PI / 180;
  drawing.joints["l_ankle"] = knee + 390 * cv::Point2d(std::cos(along), std::sin(along));
  return drawing;
}

TEST(ScanDotless, AGentleBendIsAJointWhereItBowsTheLineFarOffStraight) {
  const Skeleton stick = LoadBundled("stick");
  // 12° over a thigh and shin 400 px long: the knee stands 40 px (7 line widths) off the line from hip to ankle.
  const StickDrawing bent = WithLeftKneeBentBy(12);
  Result<std::vector<Figure>> found = Scan(bent, stick);
  ASSERT_TRUE(found) << found.error();
  ASSERT_EQ(found->size(), 1u);
  ExpectTheDrawing((*found)[0], bent, 2 * bent.line_width);
  // 7° bows it 25 px, but a stroke's drift reaches that: still read as straight.
  found = Scan(WithLeftKneeBentBy(7), stick);
  ASSERT_FALSE(found);
  EXPECT_THAT(found.error(), HasSubstr("runs straight where template `stick` has 1 joint"));
}

// `human` has collar bones and a pelvis: a stick figure's arm, one bend from neck to wrist, has a joint too few.
TEST(ScanDotless, AStickFigureIsNotReadAsAnotherTemplate) {
  Result<std::vector<Figure>> found = Scan(StickDrawing{}, LoadBundled("human"));
  ASSERT_FALSE(found);
  EXPECT_THAT(found.error(), HasSubstr("read as a figure without dots"));
  EXPECT_THAT(found.error(), HasSubstr("template `human`"));
}

// Lines that cross make a second loop: not a head, and not guessed at.
TEST(ScanDotless, CrossedLegsAreRefused) {
  StickDrawing drawing;
  std::swap(drawing.joints["l_ankle"], drawing.joints["r_ankle"]);
  Result<std::vector<Figure>> found = Scan(drawing, LoadBundled("stick"));
  ASSERT_FALSE(found);
  EXPECT_THAT(found.error(), HasSubstr("loops (where lines cross or touch); only the head may be one"));
}

}  // namespace
}  // namespace keysketch::testing
