#include "inference/term.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <set>
#include <string>

#include "inference/knowledge.hpp"

namespace situate {
namespace {

TEST(Term, ParsesAndPrintsTheContractsActionStrings) {
  for (const char* s : {"move(shelf3)", "bring(soda,shelf2)", "rain", "f(g(X),_,'two words')"}) {
    auto t = parse_term(s);
    ASSERT_TRUE(t) << t.error().str();
    if (std::string(s).find('\'') == std::string::npos) {
      EXPECT_EQ(t->str(), s);
    }
  }
  EXPECT_EQ(parse_term(" bring( soda , shelf2 ) ")->str(), "bring(soda,shelf2)");
}

TEST(Term, RejectsMalformedTextWithTheColumn) {
  for (const char* s : {"", "move(", "move(a,)", "move(a) b", "X(a)", "'open", "(a)"}) {
    auto t = parse_term(s);
    ASSERT_FALSE(t) << s;
    EXPECT_NE(t.error().message.find("column"), std::string::npos) << t.error().message;
  }
  std::string deep;
  for (int i = 0; i < 200; ++i) deep += "f(";
  EXPECT_FALSE(parse_term(deep + "a"));
}

TEST(Term, MatchBindsVariablesConsistently) {
  Bindings b;
  ASSERT_TRUE(match(*parse_term("seen(Item,Shelf)"), *parse_term("seen(soda,shelf3)"), b));
  EXPECT_EQ(b.find("Item")->str(), "soda");
  EXPECT_EQ(substitute(*parse_term("bring(Item,Shelf)"), b).str(), "bring(soda,shelf3)");
  Bindings c;
  EXPECT_FALSE(match(*parse_term("same(X,X)"), *parse_term("same(a,b)"), c));
  EXPECT_EQ(c.size(), 0u);  // left as it was
  EXPECT_TRUE(match(*parse_term("same(_,_)"), *parse_term("same(a,b)"), c));
}

TEST(FactBase, SolvesConjunctionsWithNegation) {
  FactBase kb;
  for (const char* f :
       {"on(soup,shelf1)", "on(beer,shelf1)", "belongs(soup,shelf2)", "belongs(beer,shelf1)"})
    kb.add(*parse_term(f));
  auto sols = kb.all_solutions({*parse_term("on(I,N)")}, {*parse_term("belongs(I,N)")}, {});
  ASSERT_EQ(sols.size(), 1u);  // only the soup is on a wrong shelf
  EXPECT_EQ(sols[0].find("I")->str(), "soup");
}

// The ground questions are answered from a hash of the facts that points into their ordered
// set: against a plain set, through adds, erasures, copies (the source then gone), moves and
// assignments, on random facts and questions.
TEST(FactBase, GroundQuestionsHoldThroughCopiesMovesAndErasures) {
  std::mt19937_64 rng(7);
  auto fact = [&] {
    const std::string item = "item" + std::to_string(rng() % 30);
    const std::string shelf = "shelf" + std::to_string(rng() % 6);
    return rng() % 2 ? Term("belongs", {Term(item), Term(shelf)})
                     : Term("on", {Term(item), Term(shelf)});
  };
  auto kb = std::make_unique<FactBase>();
  std::set<Term> model;
  int asked = 0;
  for (int step = 0; step < 4000; ++step) {
    switch (rng() % 8) {
      case 0:
      case 1:
      case 2: {
        Term f = fact();
        model.insert(f);
        kb->add(std::move(f));
        break;
      }
      case 3: {
        const Term f = fact();
        EXPECT_EQ(kb->erase(f), model.erase(f) > 0);
        break;
      }
      case 4: {  // a copy, and the original gone
        FactBase copy(*kb);
        kb.reset();
        kb = std::make_unique<FactBase>(copy);
        break;
      }
      case 5: {  // moved out and back
        FactBase moved(std::move(*kb));
        kb = std::make_unique<FactBase>();
        *kb = std::move(moved);
        break;
      }
      case 6: {  // copy-assigned over another
        FactBase other;
        other.add(fact());
        other = *kb;
        kb = std::make_unique<FactBase>(std::move(other));
        break;
      }
      default:
        break;
    }
    for (int q = 0; q < 5; ++q, ++asked) {
      const Term f = fact();
      ASSERT_EQ(kb->contains(f), model.count(f) > 0) << f.str() << " at step " << step;
    }
    ASSERT_EQ(kb->size(), model.size());
  }
  EXPECT_EQ(asked, 20000);
}

// Found by tests/fuzz/fuzz_term.cpp: a quoted atom that is not a plain name must print quoted,
// so that printing and parsing again gives the same term (help answers are stored as text).
TEST(Term, QuotedAtomsPrintBackAsTheSameTerm) {
  for (const char* text : {"''", "at('a,b',shelf1)", "say('hello world')", "at(soda,shelf1)"}) {
    auto t = parse_term(text);
    ASSERT_TRUE(t.ok()) << text;
    auto again = parse_term(t->str());
    ASSERT_TRUE(again.ok()) << t->str();
    EXPECT_EQ(*again, *t) << text << " printed as " << t->str();
  }
  EXPECT_EQ(parse_term("at('a,b',shelf1)")->arity(), 2u);
  EXPECT_EQ(parse_term("at(soda,shelf1)")->str(), "at(soda,shelf1)");
}

}  // namespace
}  // namespace situate
