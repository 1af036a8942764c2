#include "WallDeposition.H"
#include "wallPolyPatch.H"
#include "checkedDictionary.H"
#include "releasedParcelMarker.H"

template<class CloudType>
const Foam::Enum<typename Foam::WallDeposition<CloudType>::actionType>
Foam::WallDeposition<CloudType>::actionTypeNames
({
    { actionType::deposit, "deposit" },
    { actionType::rebound, "rebound" },
    { actionType::escape, "escape" },
});


template<class CloudType>
Foam::WallDeposition<CloudType>::WallDeposition
(
    const dictionary& dict,
    CloudType& owner
)
:
    PatchInteractionModel<CloudType>(dict, owner, typeName),
    action_(owner.mesh().boundaryMesh().size(), actionType::none),
    e_(action_.size(), scalar(1)),
    mu_(action_.size(), scalar(0)),
    redeposit_(true),
    nDeposited_(action_.size(), Zero)
{
    const dictionary& cd = this->coeffDict();
    const resuspension::checkedDictionary checked(cd, {"patches", "U"});
    redeposit_ = checked.switchOrDefault("redeposit", true);
    checked.checkUnknown();
    const polyBoundaryMesh& bm = owner.mesh().boundaryMesh();
    if (!cd.isDict("patches"))
    {
        FatalIOErrorInFunction(cd)
            << "Missing sub-dictionary 'patches': expected entries"
            << " <patch> { type deposit|rebound|escape; } for patches of "
            << bm.names() << exit(FatalIOError);
    }
    const dictionary& pd = cd.subDict("patches");
    for (const entry& ent : pd)
    {
        const word& name = ent.keyword();
        const label patchi = bm.findPatchID(name);
        if (patchi < 0)
        {
            FatalIOErrorInFunction(pd)
                << "Keyword 'patches': unknown patch " << name
                << ": expected one of " << bm.names() << exit(FatalIOError);
        }
        if (!ent.isDict())
        {
            FatalIOErrorInFunction(pd)
                << "Entry 'patches." << name << "' must be a dictionary"
                << " { type deposit|rebound|escape; }" << exit(FatalIOError);
        }
        const dictionary& d = ent.dict();
        const resuspension::checkedDictionary pdc(d, {"type"});
        const word type(d.get<word>("type"));
        if (!actionTypeNames.found(type))
        {
            FatalIOErrorInFunction(d)
                << "Keyword 'type' = " << type << " for patch " << name
                << ": expected one of " << actionTypeNames
                << exit(FatalIOError);
        }
        action_[patchi] = actionTypeNames[type];
        if (action_[patchi] == actionType::deposit && !isA<wallPolyPatch>(bm[patchi]))
        {
            FatalIOErrorInFunction(d)
                << "Keyword 'type' = deposit for patch " << name << " of type "
                << bm[patchi].type() << ": deposit needs a wall patch"
                << exit(FatalIOError);
        }
        if (action_[patchi] == actionType::rebound)
        {
            e_[patchi] = pdc.scalarInRange("e", 0, true, 1, true, "[-]");
            mu_[patchi] = pdc.scalarInRange("mu", 0, true, 1, true, "[-]");
        }
        pdc.checkUnknown();
    }

    // Every patch a parcel can hit must say what happens there (constraint
    // patches - processor, cyclic, empty, symmetry, wedge - keep OpenFOAM's
    // own handling)
    wordList missing;
    forAll(bm, patchi)
    {
        if
        (
            action_[patchi] == actionType::none
         && !polyPatch::constraintType(bm[patchi].type())
        )
        {
            missing.append(bm[patchi].name());
        }
    }
    if (missing.size())
    {
        FatalIOErrorInFunction(pd)
            << "Keyword 'patches': no entry for patches " << missing
            << ": expected <patch> { type deposit|rebound|escape; } for every"
            << " non-constraint patch" << exit(FatalIOError);
    }
}


template<class CloudType>
Foam::WallDeposition<CloudType>::WallDeposition
(
    const WallDeposition<CloudType>& pim
)
:
    PatchInteractionModel<CloudType>(pim),
    action_(pim.action_),
    e_(pim.e_),
    mu_(pim.mu_),
    redeposit_(pim.redeposit_),
    nDeposited_(pim.nDeposited_)
{}


template<class CloudType>
bool Foam::WallDeposition<CloudType>::correct
(
    typename CloudType::parcelType& p,
    const polyPatch& pp,
    bool& keepParticle
)
{
    const label patchi = pp.index();
    actionType act = action_[patchi];
    scalar e = e_[patchi], mu = mu_[patchi];

    if (act == actionType::none) return false;

    if
    (
        act == actionType::deposit && !redeposit_
     && p.typeId() == resuspension::releasedTypeId
    )
    {
        act = actionType::rebound;
        e = 1;
        mu = 0;
    }

    vector& U = p.U();
    switch (act)
    {
        case actionType::deposit:
        {
            keepParticle = true;
            p.active(false);
            U = Zero;
            nDeposited_[patchi]++;
            break;
        }
        case actionType::escape:
        {
            keepParticle = false;
            p.active(false);
            U = Zero;
            break;
        }
        default:
        {
            keepParticle = true;
            p.active(true);
            vector nw, Up;
            this->owner().patchData(p, pp, nw, Up);
            U -= Up;
            const scalar Un = U & nw;
            const vector Ut = U - Un*nw;
            if (Un > 0) U -= (1.0 + e)*Un*nw;
            U -= mu*Ut;
            U += Up;
        }
    }
    return true;
}


template<class CloudType>
void Foam::WallDeposition<CloudType>::info(Ostream& os)
{
    PatchInteractionModel<CloudType>::info(os);
    // the patches every processor has (processor patches differ in number)
    const label nGlobal = this->owner().mesh().boundaryMesh().nNonProcessor();
    labelList n(SubList<label>(nDeposited_, nGlobal));
    Pstream::listCombineGather(n, plusEqOp<label>());
    forAll(n, patchi)
    {
        if (action_[patchi] == actionType::deposit)
        {
            os  << "    wallDeposition: "
                << this->owner().mesh().boundaryMesh()[patchi].name()
                << " deposited by impact since start = " << n[patchi] << nl;
        }
    }
}
