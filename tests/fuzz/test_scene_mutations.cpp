// A bounded mutation loop over the scene parser and validator (issue 7's fuzzing, in the test suite):
// take the repository's real scenes, damage them in the ways files get damaged (flipped bytes, truncation,
// deleted or duplicated lines, a number replaced by garbage, NaN, infinity, huge values, binary junk), and
// require that every input is either accepted or rejected with a SceneError whose message names the key or
// the file, never a crash, a hang or any other exception. Seeded: the same mutations every run.
// Longer runs on demand: SCENE_MUTATIONS=200000 ./scene_mutation_tests
#include <gtest/gtest.h>

#include <gsl/gsl_rng.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string mutate(std::string text, gsl_rng* rng) {
  auto pick = [&](std::size_t n) { return n == 0 ? std::size_t{0} : gsl_rng_uniform_int(rng, n); };
  static const std::vector<std::string> junk{".nan", ".inf", "-.inf", "1e400", "-1e308", "0", "-1", "[]", "{}",
                                             "[1, 2]", "null", "~", "yes", "\"text\"", "0x1F", "1e-400",
                                             "- a\n- b", "{a: 1}", "&anchor 3", "*alias", "!!binary AAAA"};
  const int edits = 1 + static_cast<int>(pick(3));
  for (int e = 0; e < edits; ++e) {
    switch (pick(7)) {
      case 0:  // flip a byte
        if (!text.empty()) text[pick(text.size())] = static_cast<char>(pick(256));
        break;
      case 1:  // truncate
        text.resize(pick(text.size() + 1));
        break;
      case 2: {  // delete a line
        const std::size_t at = text.find('\n', pick(text.size()));
        const std::size_t end = at == std::string::npos ? std::string::npos : text.find('\n', at + 1);
        if (at != std::string::npos) text.erase(at, end == std::string::npos ? std::string::npos : end - at);
        break;
      }
      case 3: {  // duplicate a line (duplicate keys)
        const std::size_t at = text.rfind('\n', pick(text.size()));
        const std::size_t start = at == std::string::npos ? 0 : at + 1;
        const std::size_t end = text.find('\n', start);
        if (end != std::string::npos) text.insert(end + 1, text.substr(start, end - start + 1));
        break;
      }
      case 4: {  // replace the value after a ':' with junk
        const std::size_t colon = text.find(':', pick(text.size()));
        if (colon != std::string::npos) {
          const std::size_t end = text.find_first_of("\n,}", colon + 1);
          text.replace(colon + 1, (end == std::string::npos ? text.size() : end) - colon - 1,
                       " " + junk[pick(junk.size())]);
        }
        break;
      }
      case 5: {  // binary garbage inserted
        std::string g;
        for (std::size_t k = 0, n = 1 + pick(16); k < n; ++k) g += static_cast<char>(pick(256));
        text.insert(pick(text.size() + 1), g);
        break;
      }
      default: {  // an unknown key
        text.insert(0, "unknown_key_" + std::to_string(pick(100)) + ": 1\n");
        break;
      }
    }
  }
  return text;
}

TEST(SceneMutations, EveryDamagedSceneIsAcceptedOrRejectedWithAMessageNamingTheKeyOrFile) {
  const std::string dir = std::string(JANSSEN_SOURCE_DIR);
  const std::vector<std::string> sources{dir + "/study/scenes/cylinder.yaml", dir + "/study/scenes/periodic.yaml",
                                         dir + "/scenes/demo-silo.yaml"};
  const char* env = std::getenv("SCENE_MUTATIONS");
  // 600 mutations per scene parse in a few seconds; enough to hit every mutation kind on every section many times.
  const long count = env ? std::atol(env) : 600;
  const auto tmp = std::filesystem::temp_directory_path() / ("scene-mutations-" + std::to_string(::getpid()));
  std::filesystem::create_directories(tmp);
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 20261213);
  long accepted = 0, rejected = 0;
  for (const std::string& source : sources) {
    const std::string original = read_text(source);
    ASSERT_FALSE(original.empty()) << source;
    for (long k = 0; k < count; ++k) {
      const std::string damaged = mutate(original, rng);
      const std::string path = (tmp / "scene.yaml").string();
      {
        std::ofstream out(path, std::ios::binary);
        out << damaged;
      }
      try {
        (void)dem::load_scene(path);
        ++accepted;
      } catch (const dem::SceneError& e) {
        ++rejected;
        const std::string message = e.what();
        // Every message starts with the file; key errors name the key path.
        EXPECT_EQ(message.rfind(path, 0), 0u) << message << "\n--- input ---\n" << damaged;
        EXPECT_GT(message.size(), path.size() + 10) << message;
      } catch (const std::exception& e) {
        ADD_FAILURE() << "not a SceneError: " << e.what() << "\n--- input ---\n" << damaged;
      }
    }
  }
  gsl_rng_free(rng);
  std::filesystem::remove_all(tmp);
  // The loop must really exercise both outcomes, or it tests nothing.
  EXPECT_GT(rejected, count / 2);
  EXPECT_GT(accepted, 0);
}

}  // namespace
