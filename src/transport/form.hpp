// Private interface behind TransportLaws: one implementation per form of the laws.
#pragma once

#include "ripples/transport_laws.hpp"

namespace ripples {

class TransportLaws::Form {
public:
    virtual ~Form() = default;
    virtual double P0(double l) const = 0;
    virtual double n_up(double l) const = 0;
    virtual double n_up_slope(double l) const = 0;
    virtual double eps(double l) const = 0;
    virtual double eps_slope(double l) const = 0;
    virtual double cot_theta(double l) const = 0;
    virtual double lower() const = 0;
    virtual double upper() const = 0;
    virtual double decay() const = 0;
    virtual const std::vector<double>& knots() const = 0;
    virtual const PowerLawTransport* power_law() const { return nullptr; }
    virtual const TransportTable* table() const { return nullptr; }
    FlatBedMoments moments;
};

}  // namespace ripples
