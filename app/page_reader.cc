#include "page_reader.h"

#include <new>

#include "keysketch/label/template_choice.h"

namespace keysketch::app {

PageRead ReadPage(const std::string& file, scan::ScanOptions options, const std::vector<Skeleton>& templates) {
  KS_CHECK(!templates.empty(), "a page is read for some template");
  PageRead first;
  scan::Page opened = scan::Page::FromFile(file);  // decoded once, read for each template
  for (size_t t = 0; t < templates.size(); ++t) {
    PageRead page;
    options.joint_count = templates[t].joint_count();
    options.template_name = templates[t].name;
    options.label_with = &templates[t];  // a figure that cannot be labeled is refused on its own, with where it differs
    options.warnings = &page.warnings;
    options.page_info = &page.info;
    try {
      page.figures = opened.Read(options);
    } catch (const std::bad_alloc&) {
      page.figures = Error{file + ": there is not enough memory to read this page"};
      return page;  // another template's read would run out too
    }
    bool fits = page.figures.ok();
    if (fits) {
      const std::vector<std::string> names(page.figures->size(), file);
      fits = TemplateMisfit(templates[t], *page.figures, names).empty();
    }
    if (fits) return page;
    if (t == 0) first = std::move(page);
  }
  return first;
}

}  // namespace keysketch::app
