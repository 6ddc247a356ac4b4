// Structured errors (core/error.hpp): the library names the field, a front end names it its own way.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../tools/field_flags.hpp"
#include "meridian/allan/allan.hpp"
#include "meridian/core/error.hpp"
#include "meridian/geodesy/reduction_request.hpp"

namespace {

using meridian::Error;
using meridian::SourceLocation;

template <class F>
Error error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no meridian::Error thrown";
  return Error("none");
}

TEST(Error, KeepsTheLocationAndTheMessageApart) {
  const Error e({"scen.toml", 7, "site.latitude_deg"}, "expected a number");
  EXPECT_STREQ(e.what(), "scen.toml:7: key 'site.latitude_deg': expected a number");
  EXPECT_EQ(e.where().file, "scen.toml");
  EXPECT_EQ(e.where().line, 7);
  EXPECT_EQ(e.field(), "site.latitude_deg");
  EXPECT_EQ(e.message(), "expected a number");
  EXPECT_EQ(e.fields(), std::vector<std::string>{"site.latitude_deg"});
  EXPECT_FALSE(e.field_in_message());
  const Error plain("no file");
  EXPECT_STREQ(plain.what(), "no file");
  EXPECT_TRUE(plain.field().empty());
  EXPECT_TRUE(plain.fields().empty());
}

TEST(Error, AboutNamesTheFieldInItsOwnText) {
  const Error e = Error::about("taus", "taus 'log:0': bad", {"estimators", "taus"});
  EXPECT_STREQ(e.what(), "taus 'log:0': bad");  // no "key '…': " prefix: the text names the field
  EXPECT_EQ(e.field(), "taus");
  EXPECT_TRUE(e.field_in_message());
  EXPECT_EQ(e.fields(), (std::vector<std::string>{"taus", "estimators", "taus"}));
}

TEST(Error, ReductionNamesEveryFieldItsMessageMentions) {
  meridian::ReduceRequest q;
  q.azimuth_deg = 30;
  q.latitude_deg = 45;
  q.longitude_deg = -71;
  const Error e = error_of([&] { meridian::reduce(q); });  // no polar motion given
  EXPECT_EQ(e.field(), "xp_arcsec");
  EXPECT_EQ(e.fields(), (std::vector<std::string>{"xp_arcsec", "yp_arcsec", "eop_file", "epoch_utc"}));
  // Every field the error lists appears in its text (so a front end can rename it there).
  for (const std::string& f : e.fields()) EXPECT_NE(e.message().find(f), std::string::npos) << f;
  // The library spells no flag.
  EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
}

TEST(Error, AllanTauSetNamesItsField) {
  const Error e = error_of([] { meridian::allan::parse_tau_set("log:0"); });
  EXPECT_EQ(e.field(), "taus");
  EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
}

TEST(FieldFlags, TellsAnErrorInFlagsFromItsFields) {
  meridian::cli::FieldFlags f;
  f("--xp-arcsec", "xp_arcsec");
  f("--yp-arcsec", "yp_arcsec");
  f("--eop", "eop_file");
  f("--at", "epoch_utc");
  f("--taus", "taus");
  const Error reduce_error({"", 0, "xp_arcsec"}, "polar motion: xp_arcsec X yp_arcsec Y, or eop_file F epoch_utc T",
                           {"yp_arcsec", "eop_file", "epoch_utc"});
  EXPECT_EQ(f.message(reduce_error), "key '--xp-arcsec': polar motion: --xp-arcsec X --yp-arcsec Y, or --eop F --at T");
  EXPECT_EQ(f.message(Error::about("taus", "taus 'x': bad")), "--taus 'x': bad");
  // A message naming its own field names it first; the same word later is a word.
  f("--plot", "plot");
  EXPECT_EQ(f.message(Error::about("plot", "plot: nothing to plot")), "--plot: nothing to plot");
  // Only the fields the error declares are renamed, whole words only: "eop_file" is not declared here,
  // and "xp_arcsec_max" is another name.
  EXPECT_EQ(f.message(Error({"", 0, "xp_arcsec"}, "xp_arcsec_max and eop_file")),
            "key '--xp-arcsec': xp_arcsec_max and eop_file");
  // A file's keys stay keys: the error is about the file, not a flag.
  const Error file_error({"s.toml", 3, "xp_arcsec"}, "expected a number");
  EXPECT_EQ(f.message(file_error), "s.toml:3: key 'xp_arcsec': expected a number");
  // A field without a flag in this command keeps its name.
  EXPECT_EQ(f.message(Error({"", 0, "bulletin"}, "expected A or B")), "key 'bulletin': expected A or B");
}

// core/error.hpp message_in: any front end's names, from the fields the error declares.
TEST(Error, MessageInAFrontEndsNames) {
  const std::string lat = "Latitude", noise = "Noise file";
  const meridian::FieldNames names = [&](const std::string& field) -> const std::string* {
    return field == "latitude_deg" ? &lat : field == "noise_file" ? &noise : nullptr;
  };
  const Error e = Error::about("latitude_deg", "give latitude_deg and noise_file (latitude_deg once)", {"noise_file"});
  EXPECT_EQ(meridian::message_in(e, names), "give Latitude and Noise file (latitude_deg once)");
  EXPECT_EQ(meridian::rename_fields("noise_file, noise_files", {"noise_file"}, names), "Noise file, noise_files");
}

TEST(FieldFlags, RegistersEveryLongOptionByItsName) {
  struct Option {  // the two calls of CLI::App and CLI::Option it makes
    std::vector<std::string> names;
    const std::vector<std::string>& get_lnames() const { return names; }
  };
  struct App {
    std::vector<const Option*> options;
    const std::vector<const Option*>& get_options() const { return options; }
  };
  const Option duration{{"duration-s"}}, rate{{"sample-rate-hz"}};  // -r has no long name to register
  const App app{{&duration, &rate}};
  meridian::cli::FieldFlags f;
  f.register_options(app);
  ASSERT_NE(f.flag_of("duration_s"), nullptr);
  EXPECT_EQ(*f.flag_of("duration_s"), "--duration-s");
  EXPECT_EQ(*f.flag_of("sample_rate_hz"), "--sample-rate-hz");
  EXPECT_EQ(f.flag_of("r"), nullptr);
}

}  // namespace
