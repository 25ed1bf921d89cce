#include "shockheat/generated_function.hpp"

#include "shockheat/errors.hpp"

namespace shockheat {

namespace {

template <class Fn>
Fn resolve(const std::string& symbol, const SymbolLookup& lookup, const std::string& where) {
  void* address = lookup(symbol);
  if (address == nullptr)
    throw ModelError("model symbol '" + symbol + "' not found in " + where);
  return reinterpret_cast<Fn>(address);
}

std::string shape_str(const Shape& s) {
  return std::to_string(s.rows) + "x" + std::to_string(s.cols);
}

// CasADi's compressed sparsity: {nrow, ncol, 1} when dense, else {nrow, ncol, colind[ncol+1],
// row[nnz]}. Dense also when the full form has nnz == nrow*ncol.
bool is_dense(const cs_int* sp) {
  const cs_int nrow = sp[0], ncol = sp[1];
  if (nrow * ncol == 0) return true;
  if (sp[2] == 1) return true;  // colind[0] is always 0 in the full form
  return sp[2 + ncol] == nrow * ncol;
}

Shape shape_of(CasadiSparsity sparsity, cs_int i, const std::string& symbol,
               const std::string& where) {
  const cs_int* sp = sparsity(i);
  if (sp == nullptr)
    throw ModelError("model symbol '" + symbol + "' in " + where + " has no sparsity for index " +
                     std::to_string(i));
  return Shape{sp[0], sp[1]};
}

}  // namespace

Shape GeneratedFunction::input_shape(const std::string& symbol, const SymbolLookup& lookup,
                                     const std::string& where, cs_int i) {
  return shape_of(resolve<CasadiSparsity>(symbol + "_sparsity_in", lookup, where), i, symbol,
                  where);
}

Shape GeneratedFunction::output_shape(const std::string& symbol, const SymbolLookup& lookup,
                                      const std::string& where, cs_int i) {
  return shape_of(resolve<CasadiSparsity>(symbol + "_sparsity_out", lookup, where), i, symbol,
                  where);
}

GeneratedFunction::GeneratedFunction(const std::string& symbol, const SymbolLookup& lookup,
                                     const std::string& where, const std::vector<Shape>& inputs,
                                     const std::vector<Shape>& outputs)
    : name_(symbol) {
  eval_ = resolve<CasadiEval>(symbol, lookup, where);
  auto work = resolve<CasadiWork>(symbol + "_work", lookup, where);
  auto sp_in = resolve<CasadiSparsity>(symbol + "_sparsity_in", lookup, where);
  auto sp_out = resolve<CasadiSparsity>(symbol + "_sparsity_out", lookup, where);
  auto n_in = resolve<CasadiCount>(symbol + "_n_in", lookup, where);
  auto n_out = resolve<CasadiCount>(symbol + "_n_out", lookup, where);

  const std::string who = "'" + symbol + "' in " + where;
  if (n_in() != static_cast<cs_int>(inputs.size()) ||
      n_out() != static_cast<cs_int>(outputs.size()))
    throw ModelError(who + " has " + std::to_string(n_in()) + " inputs and " +
                     std::to_string(n_out()) + " outputs; the contract needs " +
                     std::to_string(inputs.size()) + " and " + std::to_string(outputs.size()));
  n_in_ = inputs.size();
  n_out_ = outputs.size();

  auto require_dense_shapes = [&](CasadiSparsity sparsity, const std::vector<Shape>& want,
                                  const char* kind) {
    for (std::size_t i = 0; i < want.size(); ++i) {
      const cs_int* sp = sparsity(static_cast<cs_int>(i));
      if (sp == nullptr) throw ModelError(who + ": no sparsity for " + kind + " " + std::to_string(i));
      Shape got{sp[0], sp[1]};
      if (got.rows != want[i].rows || got.cols != want[i].cols)
        throw ModelError(who + ": " + kind + " " + std::to_string(i) + " is " + shape_str(got) +
                         ", the contract needs " + shape_str(want[i]));
      if (!is_dense(sp))
        throw ModelError(who + ": " + kind + " " + std::to_string(i) +
                         " is sparse; the contract needs dense (densify in the generator)");
    }
  };
  require_dense_shapes(sp_in, inputs, "input");
  require_dense_shapes(sp_out, outputs, "output");
  out_shapes_ = outputs;

  cs_int a = 0, r = 0, iw = 0, w = 0;
  if (work(&a, &r, &iw, &w) != 0) throw ModelError(who + ": the _work query failed");
  sz_arg_ = static_cast<std::size_t>(a);
  sz_res_ = static_cast<std::size_t>(r);
  sz_iw_ = static_cast<std::size_t>(iw);
  sz_w_ = static_cast<std::size_t>(w);
}

}  // namespace shockheat
