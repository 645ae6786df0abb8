#pragma once
// Specification (IOCA, the paper's Figure 5), the robot's words: a term it says (say(T) of a
// task, an order's outcome) rendered as a sentence from the domain's phrase templates
// ("phrases" of the domain file: i_will_bring_you(I) -> "I will bring you the {I}."), each
// {V} filled with the words for what V is bound to (an item's label, "shelf 1" for shelf1).
// A term no phrase matches is said in readable default words, never as the term itself.
// Pure: no I/O, the same term gives the same sentence.
#include <optional>
#include <string>
#include <string_view>

#include "inference/domain.hpp"
#include "inference/term.hpp"

namespace situate {

// Why a phrase cannot be used, or "" when it can: a brace left open or a {V} naming no
// variable of the pattern. The domain reader refuses such a phrase with its pointer.
std::string phrase_fault(const PhraseTemplate& phrase);

// The words for a term inside a sentence: a unit is said as its product (soda.2: "soda"),
// underscores are spaces (orange_juice: "orange juice"), a numbered place is a noun and its
// number (shelf1: "shelf 1"), a compound term its functor's words then its arguments'.
std::string words_for(const Domain& domain, const Term& t);

// The sentence for `said`: the domain's phrase whose pattern matches it (the most specific,
// fewest variables and `_`, when several do), its first letter capitalised; else words_for(said) as
// a sentence ("Looking for soda.").
std::string sentence(const Domain& domain, const Term& said);

// What ended an order, read from the dialogue manager's reason (inference/task/current_order):
// the event an expectation was "met by" (gave_up, lost(biscuits)); `cancelled` when the
// operator cancelled it, `reset` when the world was reset; nothing when the reason says none.
std::optional<Term> order_end(std::string_view reason);

// An order's status as the person waiting reads it, from the phrases for
// order_<status>(Item) (accepted, in_progress, delivered) and order_failed(Item,End), with End
// as order_end gives it (`unknown` when it gives none); defaults where the domain has none:
// "Sorry, I could not bring you the biscuits."
std::string order_sentence(const Domain& domain, std::string_view item, std::string_view status,
                           std::string_view reason);

}  // namespace situate
