// Figure files: every kind of bad input is refused with one message naming the file, the place (line:column for
// malformed text, a JSON pointer for a wrong value) and the reason; a valid figure round-trips through FigureToJson.
#include "keysketch/io/figure_file.h"
#include "keysketch/core/limits.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "temp_dir.h"

namespace keysketch::io {
namespace {

using ::testing::StartsWith;

// A T: joint 1 joined to 0, 2 and 3.
const char* const kJoints = "[[0, 0], [10, 0], [20, 0], [10, 10]]";
const char* const kBones = "[[0, 1], [1, 2], [1, 3]]";

std::string FigureText(const std::string& joints = kJoints, const std::string& bones = kBones) {
  return std::string("{\"keysketch_figure\": 1, \"joints\": ") + joints + ", \"bones\": " + bones + "}";
}

// The message ParseFigure gives for `text` as "fig.json"; fails the test when the text is accepted.
std::string ErrorOf(const std::string& text) {
  Result<Figure> figure = ParseFigure(text, "fig.json");
  EXPECT_FALSE(figure.ok()) << "accepted: " << text;
  return figure.error();
}

TEST(FigureFileTest, ValidFigureReads) {
  Result<Figure> figure = ParseFigure(FigureText(), "fig.json");
  ASSERT_TRUE(figure.ok()) << figure.error();
  ASSERT_EQ(figure->joints_px.size(), 4u);
  EXPECT_EQ(figure->joints_px[3], Eigen::Vector2d(10, 10));
  EXPECT_EQ(figure->bones, (std::vector<std::pair<int, int>>{{0, 1}, {1, 2}, {1, 3}}));
}

TEST(FigureFileTest, OptionalFieldsAreAccepted) {
  const std::string text = R"({"keysketch_figure": 1, "joints": [[0, 0], [0, 10]], "bones": [[0, 1]],
      "image": {"width": 640, "height": 480, "path": "scan.png"}, "source": "scan.png"})";
  Result<Figure> figure = ParseFigure(text, "fig.json");
  EXPECT_TRUE(figure.ok()) << figure.error();
}

TEST(FigureFileTest, MalformedJsonGivesLineAndColumn) {
  // The second joint lacks the comma before it: line 3, column 21 is its '['.
  const std::string text = "{\n  \"keysketch_figure\": 1,\n  \"joints\": [[0, 0] [10, 0]],\n  \"bones\": [[0, 1]]\n}";
  EXPECT_EQ(ErrorOf(text),
            "fig.json:3:21: not valid JSON: syntax error while parsing array - unexpected '['; expected ']'");
}

TEST(FigureFileTest, TrailingCommaGivesLineAndColumn) {
  EXPECT_EQ(ErrorOf("{\"keysketch_figure\": 1,\n}"),
            "fig.json:2:1: not valid JSON: syntax error while parsing object key - unexpected '}'; expected string "
            "literal");
}

// Another KeySketch file given for a figure is named for what it is, not by its first field's place.
TEST(FigureFileTest, AnotherKindOfKeySketchFileIsNamed) {
  EXPECT_EQ(ErrorOf(R"({"keysketch_template": 1, "name": "human", "joints": []})"),
            "fig.json: this is a KeySketch template file, not a figure file");
  EXPECT_EQ(ErrorOf(R"({"keysketch_poses": 1, "keyframes": []})"),
            "fig.json: this is a KeySketch poses file, not a figure file");
  EXPECT_EQ(ErrorOf(R"({"keysketch_figure": 1, "keysketch_poses": 1})"), "fig.json: /keysketch_poses: unknown field");
}

TEST(FigureFileTest, EmptyFile) {
  EXPECT_EQ(ErrorOf(""),
            "fig.json:1:1: not valid JSON: syntax error while parsing value - unexpected end of input; expected '[', "
            "'{', or a literal");
}

TEST(FigureFileTest, NotAnObject) { EXPECT_EQ(ErrorOf("[1, 2]"), "fig.json: /: expected an object"); }

TEST(FigureFileTest, MissingJoints) {
  EXPECT_EQ(ErrorOf(R"({"keysketch_figure": 1, "bones": []})"), "fig.json: /joints: missing");
}

TEST(FigureFileTest, MissingBones) {
  EXPECT_EQ(ErrorOf(R"({"keysketch_figure": 1, "joints": [[0, 0], [1, 1]]})"), "fig.json: /bones: missing");
}

TEST(FigureFileTest, MissingVersion) {
  EXPECT_EQ(ErrorOf(R"({"joints": [[0, 0], [1, 1]], "bones": [[0, 1]]})"), "fig.json: /keysketch_figure: missing");
}

TEST(FigureFileTest, WrongVersion) {
  EXPECT_EQ(ErrorOf(R"({"keysketch_figure": 2, "joints": [], "bones": []})"),
            "fig.json: /keysketch_figure: version 2 is not supported (1 is)");
  EXPECT_EQ(ErrorOf(R"({"keysketch_figure": "1", "joints": [], "bones": []})"),
            "fig.json: /keysketch_figure: expected an integer");
  // Too large for a long long: not wrapped round to -1.
  EXPECT_EQ(ErrorOf(R"({"keysketch_figure": 18446744073709551615, "joints": [], "bones": []})"),
            "fig.json: /keysketch_figure: integer too large");
}

TEST(FigureFileTest, UnknownField) {
  EXPECT_EQ(ErrorOf(R"({"keysketch_figure": 1, "joints": [[0, 0], [1, 1]], "bone": [[0, 1]]})"),
            "fig.json: /bone: unknown field");
  EXPECT_EQ(ErrorOf(R"({"keysketch_figure": 1, "joints": [[0, 0], [1, 1]], "bones": [[0, 1]],
                        "image": {"widht": 640}})"),
            "fig.json: /image/widht: unknown field");
}

TEST(FigureFileTest, BadImageValues) {
  auto with_image = [](const std::string& image) {
    return R"({"keysketch_figure": 1, "joints": [[0, 0], [1, 1]], "bones": [[0, 1]], "image": )" + image + "}";
  };
  EXPECT_EQ(ErrorOf(with_image(R"({"width": "640"})")), "fig.json: /image/width: expected a number");
  EXPECT_EQ(ErrorOf(with_image(R"({"height": 0})")), "fig.json: /image/height: must be a positive number of pixels");
  EXPECT_EQ(ErrorOf(with_image(R"({"path": 7})")), "fig.json: /image/path: expected a string");
  EXPECT_EQ(ErrorOf(with_image("[]")), "fig.json: /image: expected an object");
}

TEST(FigureFileTest, JointsNotAnArray) { EXPECT_EQ(ErrorOf(FigureText("{}")), "fig.json: /joints: expected an array"); }

TEST(FigureFileTest, JointThatIsNotXY) {
  EXPECT_EQ(ErrorOf(FigureText("[[0, 0], [10, 0, 5], [20, 0], [10, 10]]")), "fig.json: /joints/1: expected [x, y]");
  EXPECT_EQ(ErrorOf(FigureText("[[0, 0], [10], [20, 0], [10, 10]]")), "fig.json: /joints/1: expected [x, y]");
  EXPECT_EQ(ErrorOf(FigureText("[[0, 0], 10, [20, 0], [10, 10]]")), "fig.json: /joints/1: expected an array");
  EXPECT_EQ(ErrorOf(FigureText("[[0, 0], {\"x\": 10, \"y\": 0}, [20, 0], [10, 10]]")),
            "fig.json: /joints/1: expected an array");
}

TEST(FigureFileTest, NonNumberCoordinate) {
  EXPECT_EQ(ErrorOf(FigureText("[[0, 0], [10, 0], [20, \"0\"], [10, 10]]")),
            "fig.json: /joints/2/1: expected a number");
  EXPECT_EQ(ErrorOf(FigureText("[[0, 0], [10, 0], [null, 0], [10, 10]]")), "fig.json: /joints/2/0: expected a number");
}

TEST(FigureFileTest, NanIsASyntaxError) {
  // JSON has no NaN literal; the column is that of the N.
  const std::string error = ErrorOf(FigureText("[[0, 0], [NaN, 0], [20, 0], [10, 10]]"));
  EXPECT_THAT(error, StartsWith("fig.json:1:45: not valid JSON: syntax error while parsing value - invalid literal"));
  EXPECT_EQ(ErrorOf(FigureText("[[0, 0], [Infinity, 0], [20, 0], [10, 10]]")).substr(0, 40),
            "fig.json:1:45: not valid JSON: syntax er");
}

TEST(FigureFileTest, OverflowToInfinityIsRefused) {
  // 1e999 is valid JSON syntax but no finite double: refused where it stands, not read as infinity.
  EXPECT_EQ(ErrorOf(FigureText("[[0, 0], [1e999, 0], [20, 0], [10, 10]]")),
            "fig.json:1:45: number 1e999 is out of range (not a finite number)");
  EXPECT_EQ(ErrorOf(FigureText("[[0, 0], [10, 0], [20, -1e400], [10, 10]]")),
            "fig.json:1:58: number -1e400 is out of range (not a finite number)");
}

TEST(FigureFileTest, ValidateFigureRefusesNonFiniteCoordinates) {
  // Figures from elsewhere (the app's canvas) do not pass through JSON.
  Figure figure;
  figure.joints_px = {{0, 0}, {std::numeric_limits<double>::infinity(), 0}};
  figure.bones = {{0, 1}};
  EXPECT_EQ(ValidateFigure(figure, "canvas").error(), "canvas: /joints/1: coordinates are not finite numbers");
  figure.joints_px[1] = {0, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_EQ(ValidateFigure(figure, "canvas").error(), "canvas: /joints/1: coordinates are not finite numbers");
}

TEST(FigureFileTest, TooFewJoints) {
  EXPECT_EQ(ErrorOf(FigureText("[[0, 0]]", "[]")), "fig.json: /joints: a figure needs at least 2 joints, found 1");
}

TEST(FigureFileTest, DuplicateJoints) {
  EXPECT_EQ(ErrorOf(FigureText("[[0, 0], [10, 0], [20, 0], [10, 0]]")),
            "fig.json: /joints/3: duplicate of joint 1 at (10.0, 0.0); each joint must be drawn once");
}

TEST(FigureFileTest, CoincidentJoints) {
  // 0.3·√2 ≈ 0.42 px apart: one joint drawn twice.
  EXPECT_EQ(ErrorOf(FigureText("[[0, 0], [10, 0], [20, 0], [10.3, 0.3]]")),
            "fig.json: /joints/3: coincides with joint 1 at (10.0, 0.0); each joint must be drawn once");
  // 0.5 px apart is two joints.
  EXPECT_TRUE(ParseFigure(FigureText("[[0, 0], [10, 0], [20, 0], [10, 0.5]]"), "fig.json").ok());
}

TEST(FigureFileTest, BoneNotAPair) {
  EXPECT_EQ(ErrorOf(FigureText(kJoints, "[[0, 1], [1, 2, 3], [1, 3]]")), "fig.json: /bones/1: expected [joint, joint]");
  EXPECT_EQ(ErrorOf(FigureText(kJoints, "[[0, 1], [1, 2.5], [1, 3]]")), "fig.json: /bones/1/1: expected an integer");
  EXPECT_EQ(ErrorOf(FigureText(kJoints, "[[0, 1], [\"1\", 2], [1, 3]]")), "fig.json: /bones/1/0: expected an integer");
}

TEST(FigureFileTest, ZeroLengthBone) {
  EXPECT_EQ(ErrorOf(FigureText(kJoints, "[[0, 1], [2, 2], [1, 3]]")),
            "fig.json: /bones/1: zero-length bone: it joins joint 2 to itself");
}

TEST(FigureFileTest, BoneIndexOutOfRange) {
  EXPECT_EQ(ErrorOf(FigureText(kJoints, "[[0, 1], [1, 4], [1, 3]]")),
            "fig.json: /bones/1: joint index out of range (the figure has 4 joints)");
  EXPECT_EQ(ErrorOf(FigureText(kJoints, "[[0, 1], [-1, 2], [1, 3]]")),
            "fig.json: /bones/1: joint index out of range (the figure has 4 joints)");
  EXPECT_EQ(ErrorOf(FigureText(kJoints, "[[0, 1], [1, 18446744073709551615], [1, 3]]")),
            "fig.json: /bones/1/1: integer too large");
}

TEST(FigureFileTest, BoneListedTwice) {
  EXPECT_EQ(ErrorOf(FigureText(kJoints, "[[0, 1], [1, 2], [1, 0]]")), "fig.json: /bones/2: bone 1-0 is listed twice");
  EXPECT_EQ(ErrorOf(FigureText(kJoints, "[[0, 1], [0, 1], [1, 3]]")), "fig.json: /bones/1: bone 0-1 is listed twice");
}

TEST(FigureFileTest, Cycle) {
  EXPECT_EQ(ErrorOf(FigureText(kJoints, "[[0, 1], [1, 2], [2, 0], [1, 3]]")),
            "fig.json: /bones/2: bone 2-0 closes a cycle; a stick figure is a tree (remove one bone of the loop)");
}

TEST(FigureFileTest, TwoPieces) {
  EXPECT_EQ(ErrorOf(FigureText(kJoints, "[[0, 1], [2, 3]]")),
            "fig.json: /bones: the figure is in 2 separate pieces; every joint must be joined");
  EXPECT_EQ(ErrorOf(FigureText(kJoints, "[]")),
            "fig.json: /bones: the figure is in 4 separate pieces; every joint must be joined");
}

TEST(FigureFileTest, ReadFigureNamesThePath) {
  testing::TempDir dir;
  const std::string path = dir.Write("walk01.json", FigureText(kJoints, "[[0, 1], [1, 1], [1, 3]]"));
  Result<Figure> figure = ReadFigure(path);
  ASSERT_FALSE(figure.ok());
  EXPECT_EQ(figure.error(), path + ": /bones/1: zero-length bone: it joins joint 1 to itself");
  const std::string good = dir.Write("good.json", FigureText());
  EXPECT_TRUE(ReadFigure(good).ok()) << ReadFigure(good).error();
}

TEST(FigureFileTest, EmptyFileOnDisk) {
  testing::TempDir dir;
  const std::string path = dir.Write("empty.json", "");
  EXPECT_THAT(ReadFigure(path).error(), StartsWith(path + ":1:1: not valid JSON: "));
}

TEST(FigureFileTest, FileThatDoesNotExist) {
  testing::TempDir dir;
  const std::string path = dir / "missing.json";
  EXPECT_EQ(ReadFigure(path).error(), path + ": cannot open the file");
}

TEST(FigureFileTest, FolderInsteadOfFile) {
  testing::TempDir dir;
  EXPECT_EQ(ReadFigure(dir.path().string()).error(), dir.path().string() + ": is a folder, not a file");
}

TEST(FigureFileTest, FileTooLarge) {
  // A sparse file one byte over the limit: refused from its size, before anything is read.
  testing::TempDir dir;
  const std::string path = dir / "huge.json";
  { std::ofstream(path, std::ios::binary) << ' '; }
  std::error_code ec;
  std::filesystem::resize_file(path, kMaxJsonFileBytes + 1, ec);
  if (ec) GTEST_SKIP() << "cannot make a sparse file: " << ec.message();
  EXPECT_EQ(ReadFigure(path).error(), path + ": the file is 67108865 bytes; at most 67108864 are read");
}

TEST(FigureFileTest, RoundTripThroughFigureToJson) {
  Figure figure;
  figure.joints_px = {{0.1, 1.0 / 3}, {512.25, -7.5}, {1e-7, 123456.789}, {-40, 2.0 / 3}, {300, 300}};
  figure.bones = {{1, 0}, {1, 2}, {3, 1}, {2, 4}};
  ASSERT_TRUE(ValidateFigure(figure, "made").ok());
  const std::string text = FigureToJson(figure);
  Result<Figure> back = ParseFigure(text, "round-trip");
  ASSERT_TRUE(back.ok()) << back.error() << "\n" << text;
  EXPECT_EQ(back->joints_px, figure.joints_px);  // exactly: doubles are written to read back the same
  EXPECT_EQ(back->bones, figure.bones);
  EXPECT_EQ(FigureToJson(*back), text);
}

}  // namespace
}  // namespace keysketch::io
