// The folders templates are found in: a name is the bundled template's, else the artist's own
// (UserTemplateFolder(), the XDG data folder); the artist's templates load on their own, and one that would hide a
// bundled template is left out with a reason.
#include "keysketch/io/template_folders.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "keysketch/io/data_folder.h"
#include "keysketch/io/template_file.h"
#include "temp_dir.h"

namespace keysketch::io {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Sets an environment variable for one test and puts it back after.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    const char* was = std::getenv(name);
    had_ = was != nullptr;
    if (had_) was_ = was;
    if (value) {
      setenv(name, value, 1);
    } else {
      unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (had_) {
      setenv(name_, was_.c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  bool had_ = false;
  std::string was_;
};

// The bundled `stick` template saved as the artist's `name` (the file's name and the name in it, unless `inside`).
void KeepStickAs(const fs::path& folder, const std::string& name, std::string inside = "") {
  if (inside.empty()) inside = name;
  std::ifstream in(TemplateFilePath("stick", KEYSKETCH_TEMPLATE_DIR));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string stick = "\"name\": \"stick\"";
  ASSERT_NE(text.find(stick), std::string::npos);
  text.replace(text.find(stick), stick.size(), "\"name\": \"" + inside + "\"");
  fs::create_directories(folder);
  std::ofstream(folder / (name + ".json")) << text;
}

TEST(TemplateFoldersTest, TheUserFolderFollowsTheXdgRule) {
  {
    ScopedEnv data("XDG_DATA_HOME", "/data/anna");
    EXPECT_EQ(UserTemplateFolder(), "/data/anna/keysketch/templates");
  }
  ScopedEnv home("HOME", "/home/anna");
  {
    ScopedEnv data("XDG_DATA_HOME", nullptr);
    EXPECT_EQ(UserTemplateFolder(), "/home/anna/.local/share/keysketch/templates");
  }
  {
    ScopedEnv data("XDG_DATA_HOME", "relative/data");  // invalid by the rule: ignored
    EXPECT_EQ(UserTemplateFolder(), "/home/anna/.local/share/keysketch/templates");
  }
  ScopedEnv no_home("HOME", nullptr);
  ScopedEnv data("XDG_DATA_HOME", nullptr);
  EXPECT_EQ(UserTemplateFolder(), "");
  EXPECT_TRUE(LoadUserTemplates(KEYSKETCH_TEMPLATE_DIR).templates.empty());
}

TEST(TemplateFoldersTest, ANameIsTheBundledTemplateElseTheArtistsOwn) {
  testing::TempDir dir;
  ScopedEnv data("XDG_DATA_HOME", dir.path().c_str());
  const fs::path own = dir.path() / "keysketch" / "templates";
  KeepStickAs(own, "mine");
  KeepStickAs(own, "human");  // would hide the bundled `human`
  EXPECT_EQ(TemplateFilePath("mine", KEYSKETCH_TEMPLATE_DIR), (own / "mine.json").string());
  EXPECT_EQ(PriorFilePath("mine", KEYSKETCH_TEMPLATE_DIR), (own / "mine.prior.json").string());
  EXPECT_EQ(TemplateFilePath("human", KEYSKETCH_TEMPLATE_DIR), std::string(KEYSKETCH_TEMPLATE_DIR) + "/human.json");
  Result<Skeleton> mine = LoadSkeleton("mine", KEYSKETCH_TEMPLATE_DIR);
  ASSERT_TRUE(mine) << mine.error();
  EXPECT_EQ(mine->joint_count(), 11);
  // Listed on their own, `human` left out with the reason; the bundled folder lists only the bundled.
  FolderTemplates listed = LoadUserTemplates(KEYSKETCH_TEMPLATE_DIR);
  ASSERT_EQ(listed.templates.size(), 1u);
  EXPECT_EQ(listed.templates[0].joint_count(), 11);
  EXPECT_THAT(listed.problems, ElementsAre((own / "human.json").string() +
                                           ": left out: `human` is a bundled template's name; rename the file"));
  EXPECT_THAT(TemplateNamesIn(KEYSKETCH_TEMPLATE_DIR), ElementsAre("human", "quadruped", "stick"));
  // A template of theirs that does not read is left out with its file and reason; the others still load.
  std::ofstream(own / "broken.json") << "{";
  listed = LoadUserTemplates(KEYSKETCH_TEMPLATE_DIR);
  EXPECT_EQ(listed.templates.size(), 1u);
  ASSERT_EQ(listed.problems.size(), 2u);
  EXPECT_THAT(listed.problems[0], HasSubstr((own / "broken.json").string() + ":1:2: not valid JSON"));
  // One whose name is not its file's would be saved in a project under a name that finds another template.
  KeepStickAs(own, "copy", "stick");
  listed = LoadUserTemplates(KEYSKETCH_TEMPLATE_DIR);
  EXPECT_EQ(listed.templates.size(), 1u);
  EXPECT_THAT(listed.problems, ::testing::Contains((own / "copy.json").string() +
                                                   ": left out: the template in it is named `stick`, not `copy`"));
}

}  // namespace
}  // namespace keysketch::io
