// Placeholder until the first `superclothoid compare -o docs/results` run.
constexpr double kFrontTimeStep = 1e-3;
const FrontPoint kFront[] = {
    {RodModel::SuperClothoid, 4, 1e-2, 1e-2},
};
