// Notations <-> our inventory (coarticulation/notation.h): losslessness over every CMUdict symbol
// and stress digit, the anchors the paper fixes, and refusal of unknown labels.
#include <catch2/catch.hpp>

#include <string>

#include "coarticulation/function_words.h"
#include "coarticulation/notation.h"
#include "coarticulation/vocabulary/phoneme_classes.h"

using namespace jali;

namespace {
const char* const kCmuVowels[] = {"AA", "AE", "AH", "AO", "AW", "AY", "EH", "ER", "EY",
                                  "IH", "IY", "OW", "OY", "UH", "UW"};
const char* const kCmuConsonants[] = {"B",  "CH", "D", "DH", "F", "G",  "HH", "JH",
                                      "K",  "L",  "M", "N",  "NG", "P", "R",  "S",
                                      "SH", "T",  "TH", "V", "W",  "Y", "Z",  "ZH"};

StressedPhoneme one(const std::optional<PhonemeSpelling>& s) {
  REQUIRE(s.has_value());
  REQUIRE(s->count == 1);
  return s->items[0];
}
}  // namespace

TEST_CASE("notation: every CMUdict symbol with every stress digit round-trips through ARPAbet") {
  int checked = 0;
  for (const char* v : kCmuVowels) {
    for (char d : {'0', '1', '2'}) {
      const std::string label = std::string(v) + d;
      INFO(label);
      StressedPhoneme p = one(from_arpabet(label));
      CHECK(static_cast<int>(p.stress) == d - '0');
      CHECK(to_arpabet(p) == label);
      ++checked;
    }
  }
  for (const char* c : kCmuConsonants) {
    INFO(c);
    StressedPhoneme p = one(from_arpabet(c));
    CHECK(p.stress == Stress::None);
    CHECK(to_arpabet(p) == c);
    ++checked;
  }
  CHECK(checked == 15 * 3 + 24);
}

TEST_CASE("notation: ARPAbet anchors (AH0 -> AX, AH1/AH2 -> UX, ER, HH -> h), case-insensitive") {
  CHECK(one(from_arpabet("AH0")) == StressedPhoneme{Phoneme::AX, Stress::None});
  CHECK(one(from_arpabet("AH1")) == StressedPhoneme{Phoneme::UX, Stress::Primary});
  CHECK(one(from_arpabet("AH2")) == StressedPhoneme{Phoneme::UX, Stress::Secondary});
  CHECK(one(from_arpabet("ER1")) == StressedPhoneme{Phoneme::ER, Stress::Primary});
  CHECK(one(from_arpabet("HH")) == StressedPhoneme{Phoneme::h, Stress::None});
  CHECK(one(from_arpabet("hh")) == StressedPhoneme{Phoneme::h, Stress::None});
  CHECK(one(from_arpabet("ah1")) == StressedPhoneme{Phoneme::UX, Stress::Primary});
  CHECK(one(from_arpabet("DH")).phoneme == Phoneme::D);
  CHECK(one(from_arpabet("TH")).phoneme == Phoneme::T);
  CHECK(one(from_arpabet("NG")).phoneme == Phoneme::N);
  CHECK(one(from_arpabet("AH")) == StressedPhoneme{Phoneme::AX, Stress::None});  // no digit = 0
  for (const char* pause : {"sil", "SIL", "sp", "spn", ""}) {
    INFO(pause);
    CHECK(one(from_arpabet(pause)).phoneme == Phoneme::Silence);
  }
}

TEST_CASE("notation: unknown ARPAbet labels are refused, never mapped to a default") {
  for (const char* bad : {"XX", "AH3", "B1", "sil0", "1", "A", "AHH0", "UX", "IX", " AA1"}) {
    INFO(bad);
    CHECK_FALSE(from_arpabet(bad).has_value());
  }
}

TEST_CASE("notation: to_arpabet writes the nearest CMUdict symbol for the rest of the inventory") {
  CHECK(to_arpabet({Phoneme::IX, Stress::None}) == "IH0");
  CHECK(to_arpabet({Phoneme::UX, Stress::None}) == "AH0");
  CHECK(to_arpabet({Phoneme::Silence, Stress::None}) == "sil");
  CHECK(to_arpabet({Phoneme::Breath, Stress::None}) == "sil");
  for (int i = 0; i < kPhonemeCount; ++i) {
    const auto p = static_cast<Phoneme>(i);
    INFO(apple_symbol(p));
    CHECK_FALSE(to_arpabet({p, Stress::None}).empty());
    CHECK(from_arpabet(to_arpabet({p, Stress::Primary})).has_value());
  }
}

TEST_CASE("notation: Apple symbols (Table 4 + ER) round-trip, case-sensitively") {
  for (int i = 0; i < kPhonemeCount; ++i) {
    const auto p = static_cast<Phoneme>(i);
    REQUIRE(from_apple(apple_symbol(p)) == p);
  }
  CHECK(from_apple("%") == Phoneme::Silence);
  CHECK(from_apple("@") == Phoneme::Breath);
  CHECK(from_apple("d") == Phoneme::d);
  CHECK(from_apple("D") == Phoneme::D);
  CHECK_FALSE(from_apple("ae").has_value());
  CHECK_FALSE(from_apple("").has_value());
  CHECK_FALSE(from_apple("HH").has_value());
}

TEST_CASE("notation: IPA (MFA english_mfa phone set) with modifiers, syllabics and stress marks") {
  CHECK(one(from_ipa("ɑ")).phoneme == Phoneme::AA);
  CHECK(one(from_ipa("ɑː")).phoneme == Phoneme::AA);
  CHECK(one(from_ipa("tʃ")).phoneme == Phoneme::C);
  CHECK(one(from_ipa("t͡ʃ")).phoneme == Phoneme::C);
  CHECK(one(from_ipa("dʒ")).phoneme == Phoneme::J);
  CHECK(one(from_ipa("aj")).phoneme == Phoneme::AY);
  CHECK(one(from_ipa("ow")).phoneme == Phoneme::OW);
  CHECK(one(from_ipa("tʰ")).phoneme == Phoneme::t);
  CHECK(one(from_ipa("kʷ")).phoneme == Phoneme::k);
  CHECK(one(from_ipa("pʲ")).phoneme == Phoneme::p);
  CHECK(one(from_ipa("t̪")).phoneme == Phoneme::t);
  CHECK(one(from_ipa("ɾ")).phoneme == Phoneme::d);
  CHECK(one(from_ipa("ɾ̃")).phoneme == Phoneme::n);  // exact label wins over stripping
  CHECK(one(from_ipa("ɚ")).phoneme == Phoneme::ER);
  CHECK(one(from_ipa("ə")).phoneme == Phoneme::AX);
  CHECK(one(from_ipa("ɐ")).phoneme == Phoneme::UX);
  CHECK(one(from_ipa("ɡ")).phoneme == Phoneme::g);
  CHECK(one(from_ipa("ŋ")).phoneme == Phoneme::N);
  CHECK(one(from_ipa("ɹ")).phoneme == Phoneme::r);
  CHECK(one(from_ipa("j")).phoneme == Phoneme::y);
  CHECK(one(from_ipa("ˈæ")) == StressedPhoneme{Phoneme::AE, Stress::Primary});
  CHECK(one(from_ipa("ˌi")) == StressedPhoneme{Phoneme::IY, Stress::Secondary});
  CHECK(one(from_ipa("ɹ̩")).phoneme == Phoneme::ER);

  auto n = from_ipa("n̩");
  REQUIRE(n.has_value());
  REQUIRE(n->count == 2);
  CHECK(n->items[0].phoneme == Phoneme::AX);
  CHECK(n->items[1].phoneme == Phoneme::n);
  auto l = from_ipa("ˈɫ̩");
  REQUIRE(l.has_value());
  REQUIRE(l->count == 2);
  CHECK(l->items[0] == StressedPhoneme{Phoneme::AX, Stress::Primary});
  CHECK(l->items[1] == StressedPhoneme{Phoneme::l, Stress::None});

  for (const char* bad : {"", "ˈ", "q", "AA1", "ʘ", "ə̩", "xyz"}) {
    INFO(bad);
    CHECK_FALSE(from_ipa(bad).has_value());
  }
}

TEST_CASE("notation: espeak-ng en-us mnemonics, with stress prefixes") {
  CHECK(one(from_espeak("'O:")) == StressedPhoneme{Phoneme::AO, Stress::Primary});
  CHECK(one(from_espeak("V")).phoneme == Phoneme::UX);
  CHECK(one(from_espeak("tS")).phoneme == Phoneme::C);
  CHECK(one(from_espeak("dZ")).phoneme == Phoneme::J);
  CHECK(one(from_espeak("3")).phoneme == Phoneme::ER);
  CHECK(one(from_espeak("t#")).phoneme == Phoneme::d);
  CHECK(one(from_espeak("O")).phoneme == Phoneme::AO);
  CHECK(one(from_espeak("a")).phoneme == Phoneme::AE);
  CHECK(one(from_espeak("'aI")) == StressedPhoneme{Phoneme::AY, Stress::Primary});
  CHECK(one(from_espeak("N")).phoneme == Phoneme::N);
  CHECK(one(from_espeak("_")).phoneme == Phoneme::Silence);

  auto near = from_espeak(",i@3");
  REQUIRE(near.has_value());
  REQUIRE(near->count == 2);
  CHECK(near->items[0] == StressedPhoneme{Phoneme::IH, Stress::Secondary});
  CHECK(near->items[1] == StressedPhoneme{Phoneme::r, Stress::None});
  auto syl = from_espeak("n-");
  REQUIRE(syl.has_value());
  REQUIRE(syl->count == 2);
  CHECK(syl->items[0].phoneme == Phoneme::AX);
  CHECK(syl->items[1].phoneme == Phoneme::n);

  for (const char* bad : {"", "'", "QQ", "o", "aI4", "AA1"}) {
    INFO(bad);
    CHECK_FALSE(from_espeak(bad).has_value());
  }
}

TEST_CASE("notation: every mnemonic espeak-ng prints for a pangram set is known") {
  // Captured from `espeak-ng -q -x --sep=_ -v en-us` (1.51) on words covering the en-us vowels.
  const char* const printed =
      "w_,V_t w_'O:_t#_3 f_'A:_D_3 T_'O:_t l_'0_t g_'oU_t g_'u:_s f_'U_t s_t_r_'V_t n_'3:_s "
      "l_'E_t#_3 f_'aI3_r- 'aU_3 n_,i@3 s_k_w_'e@ s_t_'A@_t n_'O@_T f_'o@_s k_j_'U@ tS_'OI_s "
      "p_r_'aI_s m_'aU_T f_'eI_s f_l_'i:_s k_'I_t d_r_'E_s t_r_'a_p b_'aa_T h_'a_p_i b_'0_t#_@L "
      "b_'V_?_n- r_'I_D_@_m dZ_'V_dZ tS_'3:_tS S_'I_p m_'E_Z_3 T_'I_n D_'E_n s_'I_N j_'E_s "
      "h_'a_t r_'oU_z_I#_z k_'0_m_@ T_'I_N_k_I_N b_'E_t#_3";
  std::string_view rest = printed;
  int n = 0;
  while (!rest.empty()) {
    const auto cut = rest.find_first_of("_ ");
    const std::string_view tok = rest.substr(0, cut);
    rest = cut == std::string_view::npos ? std::string_view{} : rest.substr(cut + 1);
    if (tok.empty()) continue;
    INFO(std::string(tok));
    CHECK(from_espeak(tok).has_value());
    ++n;
  }
  CHECK(n > 150);
}

TEST_CASE("notation: function words (convention 2) from the embedded list") {
  for (const char* w : {"the", "a", "an", "of", "and", "to", "in", "is", "was", "he", "it", "i'm"})
    CHECK(is_function_word(w));
  for (const char* w : {"water", "what", "cats", "dogs", "work", "move", "", "The"})
    CHECK_FALSE(is_function_word(w));
}

TEST_CASE("notation: every phone of MFA's english_us_mfa and english_mfa phone sets is known") {
  // english_us_mfa v2.0.0 dictionary phones, then english_mfa's extra (UK, dental, labialised).
  const char* const phones[] = {
      "aj", "aw", "b", "bʲ", "c", "cʰ", "d", "dʒ", "dʲ", "ej", "f", "fʲ", "h", "i", "iː", "j",
      "k", "kʰ", "l", "m", "mʲ", "m̩", "n", "n̩", "ow", "p", "pʰ", "pʲ", "s", "t", "tʃ", "tʰ",
      "tʲ", "v", "vʲ", "w", "z", "æ", "ç", "ð", "ŋ", "ɐ", "ɑ", "ɑː", "ɒ", "ɒː", "ɔj", "ə",
      "ɚ", "ɛ", "ɝ", "ɟ", "ɡ", "ɪ", "ɫ", "ɫ̩", "ɱ", "ɲ", "ɹ", "ɾ", "ʃ", "ʉ", "ʉː", "ʊ", "ʎ",
      "ʒ", "ʔ", "θ",
      "cʷ", "d̪", "t̪", "fʷ", "kʷ", "pʷ", "tʷ", "vʷ", "ɟʷ", "ɡʷ", "ɛː", "ɜ", "ɜː", "əw", "ɔ",
      "ɾʲ", "ɾ̃", "ʍ", "eɪ", "aɪ", "aʊ", "oʊ", "ɔɪ", "ʌ", "ɨ", "ᵻ", "t͡ʃ", "d͡ʒ"};
  for (const char* p : phones) {
    INFO(p);
    CHECK(from_ipa(p).has_value());
  }
}
