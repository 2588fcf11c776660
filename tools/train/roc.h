#pragma once

#include <vector>

namespace legd::train {

// Area under the ROC curve of scores for positives vs negatives (larger score
// = more positive): the Mann-Whitney probability that a random positive
// outscores a random negative, ties counting one half. 0.5 when either set is empty.
double RocAuc(const std::vector<double>& positive, const std::vector<double>& negative);

// True-positive rate at the threshold whose false-positive rate is at most `fpr`.
double TprAtFpr(const std::vector<double>& positive, const std::vector<double>& negative,
                double fpr);

}  // namespace legd::train
