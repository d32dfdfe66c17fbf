// A writable view of a term's vector (bounds, a cost's linear term) that
// cannot change its size: the accessors LinearConstraint::mutable_lower() /
// mutable_upper() and QuadraticCost::mutable_linear() return one.
//
//   row.mutable_upper() = b;             // b must have row.rows() entries
//   row.mutable_upper().setConstant(1);  // any Eigen operation in place
//   row.mutable_upper()[0] = 2;
//
// It is an Eigen::Map over the term's storage whose assignments check the
// size: a vector of another size throws std::invalid_argument (naming the
// term) instead of resizing the term (which would desynchronise it from its
// rows) or reading past the end of either vector. Holding one across solves
// writes unnoticed by the change tracking (linear_constraint.h).
// Binding it to an `Eigen::VectorXd&` does not compile: use `auto`.
#ifndef STEPLAB_MODEL_FIXED_SIZE_REF_H_
#define STEPLAB_MODEL_FIXED_SIZE_REF_H_

#include <Eigen/Dense>
#include <stdexcept>
#include <string>

namespace steplab::model {

class FixedSizeRef : public Eigen::Map<Eigen::VectorXd> {
 public:
  using Base = Eigen::Map<Eigen::VectorXd>;
  // kind, name and what name the vector in errors ("linear constraint
  // 'limit': upper bounds ..."); name must outlive the view (a term passes
  // its own).
  FixedSizeRef(Eigen::VectorXd* v, const char* kind, const std::string* name, const char* what)
      : Base(v->data(), v->size()), kind_(kind), name_(name), what_(what) {}
  FixedSizeRef(const FixedSizeRef&) = default;

  template <typename Derived>
  FixedSizeRef& operator=(const Eigen::DenseBase<Derived>& other) {
    CheckSize(other.size());
    Base::operator=(other.derived());
    return *this;
  }
  FixedSizeRef& operator=(const FixedSizeRef& other) {
    CheckSize(other.size());
    Base::operator=(static_cast<const Base&>(other));
    return *this;
  }
  template <typename Derived>
  FixedSizeRef& operator+=(const Eigen::DenseBase<Derived>& other) {
    CheckSize(other.size());
    Base::operator+=(other.derived());
    return *this;
  }
  template <typename Derived>
  FixedSizeRef& operator-=(const Eigen::DenseBase<Derived>& other) {
    CheckSize(other.size());
    Base::operator-=(other.derived());
    return *this;
  }
  // Indexing is checked too (std::out_of_range): a view is for small updates.
  double& operator[](Eigen::Index i) { return Base::operator[](Checked(i)); }
  double& operator()(Eigen::Index i) { return Base::operator()(Checked(i)); }

 private:
  void CheckSize(Eigen::Index n) const {
    if (n != size())
      throw std::invalid_argument(Prefix() + what_ + " assigned a vector of size " +
                                  std::to_string(n) + ", expected " + std::to_string(size()) +
                                  " (a term's sizes are fixed when it is created)");
  }
  Eigen::Index Checked(Eigen::Index i) const {
    if (i < 0 || i >= size())
      throw std::out_of_range(Prefix() + what_ + " index " + std::to_string(i) +
                              " outside [0, " + std::to_string(size()) + ")");
    return i;
  }
  std::string Prefix() const { return std::string(kind_) + " '" + *name_ + "': "; }
  const char* kind_;
  const std::string* name_;
  const char* what_;
};

}  // namespace steplab::model

#endif  // STEPLAB_MODEL_FIXED_SIZE_REF_H_
