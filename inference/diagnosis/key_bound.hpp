#pragma once
// The third key of the ranking as a bound, for the exact method: whether any completion of a
// partial assignment can have a smaller sequence key than the incumbent's, when both visit the
// same contexts (so the same route and the same order of contexts, which the visit tokens alone
// decide; routes.hpp).
//
// The key is the contexts' segments in that order, each its visit token and then its actions'
// tokens in the choices' own order (their rank). A completion's key is the partial key with the
// remaining choices' tokens inserted: a token of rank r at context c goes after the tokens of
// lower rank there. Up to the first place d where the partial key and the incumbent's differ,
// they agree; if the partial key is the larger there, a completion can be smaller only through
// an insertion at or before d whose token is not larger than the incumbent's text at that
// place. No such insertion: no completion can win, and the subtree is cut.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace situate::diagnosis {

class KeyBound {
 public:
  struct Token {
    int context = -1;
    std::size_t rank = 0;
    const std::string* text = nullptr;
  };

  // `order`: the contexts in time order (the end last, when there is one); `visit`: per context,
  // its visit token; `placed`: the tokens of the choices made; `possible`: every token a
  // remaining choice could add. True when some completion may have a smaller key than
  // `incumbent` (or the same).
  bool may_beat(const std::string& incumbent, const std::vector<int>& order,
                const std::vector<std::string>& visit, const std::vector<Token>& placed,
                std::span<const Token> possible);

 private:
  // Scratch, kept between calls (the search asks at many nodes), per context up to the one
  // where the partial key first differs from the incumbent's: its placed tokens by rank with
  // the key's length after each (none once past the difference), and its segment's offset.
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> at_;
  std::vector<std::size_t> start_;
  std::vector<std::vector<const Token*>> by_context_;  // per context: its placed tokens
  std::vector<char> in_order_;                         // per context: visited?
};

}  // namespace situate::diagnosis
