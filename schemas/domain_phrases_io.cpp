// The domain's phrases: what the robot says for a term, each template checked against its
// pattern (a {V} the pattern lacks is refused with its pointer, never said as a brace).
#include "inference/phrasing.hpp"
#include "schemas/domain_reader.hpp"

namespace situate::domain_reading {

void DomainReader::read_phrases(const json& j, Domain& d) {
  if (!j.contains("phrases")) return;
  for (const auto& [key, text] : j["phrases"].items()) {
    const Ptr p = Ptr{"/phrases"} / key;
    auto pattern = parse_term_at(key, source_, p.s);
    if (!pattern) throw Fault{pattern.error()};
    if (pattern->is_variable())
      fail(p,
           "a phrase is for a term such as i_will_bring_you(I), not a bare variable '" + key + "'");
    PhraseTemplate phrase{std::move(pattern).value(), text.get<std::string>()};
    if (const std::string why = phrase_fault(phrase); !why.empty()) fail(p, why);
    d.phrases.push_back(std::move(phrase));
  }
}

}  // namespace situate::domain_reading
