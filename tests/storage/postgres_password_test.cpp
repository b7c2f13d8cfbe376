// The password of a PostgreSQL URL is split off before a worker's command line is made of it,
// and handed on in a pgpass line that libpq reads as the URL meant it.
#include "storage/postgres_password.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

using slamtune::storage::separate_password;

TEST(PostgresPassword, TheUserPartsPasswordLeavesTheUrl) {
  const auto split = separate_password("postgresql://me:s3cret@db.lab:5433/studies");
  EXPECT_EQ(split.url, "postgresql://me@db.lab:5433/studies");
  ASSERT_TRUE(split.password.has_value());
  EXPECT_EQ(*split.password, "s3cret");
  EXPECT_EQ(split.pgpass_line, "db.lab:5433:studies:me:s3cret");
}

TEST(PostgresPassword, APasswordParameterLeavesTheUrlAndTheOthersStay) {
  const auto split = separate_password(
      "postgres://me@db.lab/studies?sslmode=require&password=p%40ss&connect_timeout=5");
  EXPECT_EQ(split.url, "postgres://me@db.lab/studies?sslmode=require&connect_timeout=5");
  ASSERT_TRUE(split.password.has_value());
  EXPECT_EQ(*split.password, "p@ss");  // percent-decoded, as libpq reads it
  EXPECT_EQ(split.pgpass_line, "db.lab:*:studies:me:p@ss");
}

TEST(PostgresPassword, ColonsAndBackslashesAreEscapedForPgpass) {
  const auto split = separate_password("postgresql://me:a%3Ab%5Cc@127.0.0.1:5432/d");
  EXPECT_EQ(split.url, "postgresql://me@127.0.0.1:5432/d");
  EXPECT_EQ(split.pgpass_line, "127.0.0.1:5432:d:me:a\\:b\\\\c");
}

TEST(PostgresPassword, AUrlWithoutAPasswordOrNotPostgresIsKept) {
  for (const std::string url :
       {"postgresql://me@db.lab:5432/studies", "sqlite:studies/a.db", "sqlite:/tmp/x:y@z.db"}) {
    const auto split = separate_password(url);
    EXPECT_EQ(split.url, url);
    EXPECT_FALSE(split.password.has_value()) << url;
  }
}

TEST(PostgresPassword, ThePrivateFileIsTheOwnersOnlyEvenWhenItWasWider) {
  const auto path = std::filesystem::temp_directory_path() / "slamtune-private-file-test";
  std::ofstream(path) << "old";
  std::filesystem::permissions(path, std::filesystem::perms::all);
  slamtune::storage::write_private_file(path, "*:*:*:me:secret\n");
  struct stat info {};
  ASSERT_EQ(::stat(path.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0600u);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "*:*:*:me:secret\n");
  std::filesystem::remove(path);
}

}  // namespace
