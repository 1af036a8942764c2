/*---------------------------------------------------------------------------*\
Class
    Foam::WallDeposition

Group
    ResusFoam patch interaction models

Description
    Patch interaction per listed patch: 'deposit' (the parcel is held at the
    wall: inactive, velocity zero; its adhesion is drawn by wallResuspension
    from the parcel's identity), 'rebound' (restitution e, tangential friction
    mu, as localInteraction) or 'escape'. Every non-constraint patch must be
    listed; constraint patches (processor, cyclic, empty, symmetry, wedge)
    keep OpenFOAM's own handling and must not be listed.
    Parcels re-entrained by wallResuspension carry a marker typeId
    (resuspension::releasedTypeId, releasedParcelMarker.H); with
    'redeposit false' they rebound elastically from deposit patches instead
    of depositing again.

Usage
    \verbatim
    patchInteractionModel wallDeposition;
    wallDepositionCoeffs
    {
        redeposit   true;
        patches
        {
            lowerWall   { type deposit; }
            upperWall   { type rebound; e 1; mu 0; }  // e, mu in [0, 1]
            outlet      { type escape; }
        }
    }
    \endverbatim

\*---------------------------------------------------------------------------*/

#ifndef WallDeposition_H
#define WallDeposition_H

#include "PatchInteractionModel.H"

namespace Foam
{

template<class CloudType>
class WallDeposition
:
    public PatchInteractionModel<CloudType>
{
public:

    enum class actionType { none, deposit, rebound, escape };
    static const Enum<actionType> actionTypeNames;

private:

    //- Per mesh patch: action, restitution, friction
    List<actionType> action_;
    scalarList e_;
    scalarList mu_;
    bool redeposit_;

    //- Per mesh patch: parcels deposited on this processor since start
    labelList nDeposited_;

public:

    TypeName("wallDeposition");

    WallDeposition(const dictionary& dict, CloudType& owner);

    WallDeposition(const WallDeposition<CloudType>& pim);

    virtual autoPtr<PatchInteractionModel<CloudType>> clone() const
    {
        return autoPtr<PatchInteractionModel<CloudType>>
        (
            new WallDeposition<CloudType>(*this)
        );
    }

    virtual ~WallDeposition() = default;

    virtual bool correct
    (
        typename CloudType::parcelType& p,
        const polyPatch& pp,
        bool& keepParticle
    );

    virtual void info(Ostream& os);

    //- Whether parcels hitting mesh patch patchi deposit there
    bool deposits(const label patchi) const
    {
        return action_[patchi] == actionType::deposit;
    }

    //- Name of the action on mesh patch patchi
    const word& actionName(const label patchi) const
    {
        static const word none("none");
        return action_[patchi] == actionType::none
            ? none : actionTypeNames[action_[patchi]];
    }
};

} // End namespace Foam

#ifdef NoRepository
    #include "WallDeposition.C"
#endif

#endif
