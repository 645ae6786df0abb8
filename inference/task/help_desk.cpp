#include "inference/task/help_desk.hpp"

#include <utility>

namespace situate {

Term help_question(const Domain& domain, const Situation& s, const Bindings& vars) {
  if (s.command && s.command->arity() == 1) {
    const Term arg = substitute(s.command->args[0], vars);
    if (domain.item(arg.str())) return Term("where", {arg});
  }
  return Term("help", {Term(s.id)});
}

const HelpRequest& HelpDesk::ask(std::string task, std::string situation, Term question,
                                 std::string reason) {
  pending_ = HelpRequest{next_id_++, std::move(task), std::move(situation), std::move(question),
                         std::move(reason)};
  sink_.on_help({*pending_, false, Term()});
  return *pending_;
}

std::optional<Error> HelpDesk::not_pending(std::uint64_t id) const {
  if (pending_ && pending_->id == id) return std::nullopt;
  return Error{"", "", "no help request " + std::to_string(id) + " is pending"};
}

Result<Term> HelpDesk::answer(std::uint64_t id, const Term& answer) {
  if (auto e = not_pending(id)) return *e;
  if (!answer.is_ground())
    return Error{"", "", "a help answer must be ground: '" + answer.str() + "'"};
  return close({*pending_, true, answer});
}

Result<Term> HelpDesk::expire(std::uint64_t id) {
  if (auto e = not_pending(id)) return *e;
  HelpEvent e{*pending_, true, Term("give_up")};
  e.expired = true;
  return close(e);
}

Term HelpDesk::close(const HelpEvent& e) {
  sink_.on_help(e);
  Term question = std::move(pending_->question);
  pending_.reset();
  return question;
}

}  // namespace situate
