#include "util/text.h"

#include <gtest/gtest.h>

#include "util/fileloc.h"

namespace smear {
namespace {

TEST(EditDistance, TableOfCases) {
    struct Case {
        const char* a;
        const char* b;
        int distance;
    };
    const Case cases[] = {
        {"", "", 0},
        {"abc", "", 3},
        {"", "abc", 3},
        {"spp", "spp", 0},
        {"posiiton", "position", 2},
        {"kitten", "sitting", 3},
        {"shuter", "shutter", 1},
    };
    for (const Case& c : cases)
        EXPECT_EQ(EditDistance(c.a, c.b), c.distance) << c.a << " vs " << c.b;
}

TEST(DidYouMean, SuggestsOnlyPlausibleTypos) {
    const std::string_view keys[] = {"position", "rotation", "scale", "time"};
    EXPECT_EQ(DidYouMean("positon", keys), " (did you mean \"position\"?)");
    EXPECT_EQ(DidYouMean("tim", keys), " (did you mean \"time\"?)");
    EXPECT_EQ(DidYouMean("banana", keys), "");
}

TEST(Diagnostic, PrintsLikeACompiler) {
    Diagnostic d{Severity::Error, {"scene.toml", 14, 3}, "object \"top\" key 2: bad"};
    EXPECT_EQ(d.ToString(), "scene.toml:14:3: error: object \"top\" key 2: bad");
    Diagnostic no_line{Severity::Warning, {"mesh.obj", 0, 0}, "no normals"};
    EXPECT_EQ(no_line.ToString(), "mesh.obj: warning: no normals");
    DiagnosticError e({d, no_line});
    EXPECT_EQ(std::string(e.what()), d.ToString() + "\n" + no_line.ToString());
}

}  // namespace
}  // namespace smear
